# StairNet nodelet parameters (private, ~). launch/stairnet.launch loads this file with
# subst_value="true", so that the find substitution in model_path resolves (roslaunch substitutes
# in comments too: keep substitution syntax out of them).
# The thresholds (line linking, clouds) can also be changed at run time with dynamic_reconfigure:
#   rosrun rqt_reconfigure rqt_reconfigure   or   rosrun dynamic_reconfigure dynparam set ...

# --- model (read once at start-up) ---
model_path: $(find stairnet_ros)/models/stairnet_v3_demo.onnx
# cpu | cuda | cuda_fp16 | openvino | vulkan (what the OpenCV build supports)
device: cpu
# If the device is unavailable: true runs on cpu with a WARN in diagnostics, false does not run.
allow_device_fallback: true

# --- inputs (read once at start-up) ---
# false: RGB only (rgb/image + rgb/camera_info); lines in image space, no clouds, no 3D.
enable_depth: true
# ExactTime needs identical stamps (realsense2_camera with align_depth has them); ApproximateTime
# (false) also matches drivers that stamp colour and depth separately.
exact_sync: false
queue_size: 5
# image_transport for rgb/image (raw, compressed, theora) and depth/image (raw, compressedDepth).
image_transport: raw
depth_image_transport: raw

# --- line linking (dynamic_reconfigure; network-input pixels) ---
linker_confidence: 0.75
max_cells: 50
min_group_cells: 2
endpoint_merge_distance: 16.0
line_merge_distance: 6.0
cell_confidence: 0.5

# --- clouds (dynamic_reconfigure) ---
min_depth: 0.2          # m; the D435i is unreliable closer than ~0.2 m
max_depth: 6.0          # m
cloud_stride: 1         # every n-th depth pixel in both directions
publish_color: true     # rgb field in ~riser_points / ~tread_points

# --- StairModel and markers (read once at start-up) ---
# A frame is "detected" with a line, or with at least this fraction of riser/tread pixels.
min_surface_fraction: 0.02
# 3D line endpoints: median depth over this fraction of the line next to each end.
endpoint_fraction: 0.15
marker_line_width: 0.02     # m
marker_max_depth_jump: 0.15 # m; marker segments across larger depth jumps are left out

# --- 3D stair model (read once at start-up; docs/stair_model.md) ---
enable_stair_model: true    # false: no geometry, StairModel geometry fields stay NaN/empty
target_frame: base_link     # frame of ~stair_model (tf), else the camera's with gravity from the IMU
fixed_frame: odom           # frame of ~tracked_stair_model
gravity_frame: odom         # gravity = its -z when tf has it (else target_frame's -z); '' = target_frame
tf_timeout: 0.05            # s a tf lookup at the image stamp may wait
imu_time_constant: 0.5      # s low-pass of the accelerometer (IMU fallback for gravity)
imu_max_age: 1.0            # s; older IMU data is not used
min_rise: 0.05              # m; plausibility limits of one step
max_rise: 0.30
min_run: 0.15
max_run: 0.50
min_surface_pixels: 400     # pixels a tread/riser needs (at cloud_stride 1)
max_tread_tilt_deg: 15.0    # degrees a tread's free plane fit may tilt from level
max_riser_tilt_deg: 15.0    # ... a riser's from vertical
enable_depth_relabel: true  # points take the class their depth shows where the network grossly contradicts it
enable_flight_extension: true # continue the flight where the depth shows the steps its rise/run predict
surface_source: network     # surfaces of the 3D model: network (masks), fused (network + depth), or depth (depth surface classifier only)
enable_cloud_filter: false  # true: riser/tread clouds keep only points on the 3D stair (~4-5 ms per 100k points)
enable_tracking: true
track_timeout: 2.0          # s without a detection before a tracked stair is forgotten
track_min_hits: 2           # detections before a track is published

# --- Footholds per step (~footholds, StairStep.foothold; dynamic_reconfigure; docs/stair_model.md) ---
foothold_front_margin: 0.04 # m a foot stays behind the nosing (+ k sigma of the nosing)
foothold_back_margin: 0.03  # m it stays in front of the next riser (+ k sigma of that riser)
foothold_side_margin: 0.05  # m it stays inside the tread's sides (+ k sigma of each side)
foothold_sigma_k: 2.0       # k: each margin grows by k times its edge's one-sigma uncertainty
min_foothold_depth: 0.05    # m; shallower or narrower footholds: FOOTHOLD_TOO_SHALLOW
