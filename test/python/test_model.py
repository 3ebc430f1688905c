import pytest
import torch
from torch import nn

from training.model import OUTPUT_NAMES, PRESETS, StairNetV3, count_parameters

# Paper table 3. The architecture of DESIGN.md section 2 (which matches the authors'
# published code layer for layer) has 7.9-9.5 % fewer parameters than the paper states,
# while its multiply-accumulates match the paper's GFLOPs to within 1 %: the paper's
# parameter column cannot be reproduced from the described network. We pin our exact
# counts and check both paper columns with the tolerances that the description allows.
PAPER = {"large": (3.0e7, 62.3), "medium": (1.7e7, 35.4), "small": (7.8e6, 16.1)}
OURS = {"large": 27_630_126, "medium": 15_653_798, "small": 7_056_670}
PARAM_TOLERANCE = 0.10
GMAC_TOLERANCE = 0.015


def multiply_accumulates(model, size, scale_to):
    """Conv MACs at size x size, scaled to scale_to x scale_to: every spatial layer's
    work grows with the input area, the pooled 1 x 1 SE/SK layers' does not."""
    macs = []
    area_scale = (scale_to / size) ** 2

    def hook(module, inputs, output):
        if isinstance(module, nn.ConvTranspose2d):
            work = inputs[0].numel() * module.weight[0].numel()
        else:
            work = output.numel() * module.weight[0].numel()
        macs.append(work * (area_scale if output.shape[-1] * output.shape[-2] > 1 else 1))

    handles = [m.register_forward_hook(hook) for m in model.modules()
               if isinstance(m, (nn.Conv2d, nn.ConvTranspose2d))]
    with torch.no_grad():
        model.eval()(torch.zeros(1, 3, size, size))
    for h in handles:
        h.remove()
    return sum(macs)


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_parameter_count_and_compute_of_presets(preset):
    model = StairNetV3(PRESETS[preset])
    params = count_parameters(model)
    assert params == OURS[preset]
    paper_params, paper_gflops = PAPER[preset]
    assert abs(params / paper_params - 1) < PARAM_TOLERANCE
    gmacs = multiply_accumulates(model, 64, scale_to=512) / 1e9
    assert abs(gmacs / paper_gflops - 1) < GMAC_TOLERANCE


@pytest.mark.parametrize("size", [64, 256])
def test_output_names_and_shapes_follow_input_size(size):
    model = StairNetV3(0.0625, size).eval()
    with torch.no_grad():
        outs = model(torch.zeros(2, 3, size, size))
    rows, cols = size // 8, size // 16
    expected = {"conf_convex": (2, 1, rows, cols), "loc_convex": (2, 4, rows, cols),
                "conf_concave": (2, 1, rows, cols), "loc_concave": (2, 4, rows, cols),
                "segmentation": (2, 3, size, size), "depth": (2, 1, size, size)}
    assert [tuple(o.shape) for o in outs] == [expected[n] for n in OUTPUT_NAMES]
    for name, out in zip(OUTPUT_NAMES, outs):
        if name != "segmentation":
            assert 0 <= float(out.min()) and float(out.max()) <= 1


def test_asymmetric_dilation_and_scaled_groups():
    model = StairNetV3(0.5, 64)
    block = model.depth_encoder[1][7]  # Dilated(16) of the 128->256 stage
    conv_a, conv_b = block.branch_a[1][0], block.branch_b[1][0]
    assert conv_a.dilation == (16, 16) and conv_b.dilation == (4, 16)
    assert conv_b.padding == conv_b.dilation
    assert conv_a.groups == 8  # 16 groups x width 0.5
    assert model.depth_encoder[0][0].body[1][0].groups == 16  # 32 x 0.5


def test_rejects_input_not_multiple_of_32():
    with pytest.raises(ValueError):
        StairNetV3(0.25, 100)
