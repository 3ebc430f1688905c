# Debian's pluginlib finds nodelet plugins through the ament resource index of every prefix in
# AMENT_PREFIX_PATH; put this workspace there (harmless on Noetic, which ignores the variable).
case ":${AMENT_PREFIX_PATH:-}:" in
  *":$CATKIN_ENV_HOOK_WORKSPACE:"*) ;;
  *) export AMENT_PREFIX_PATH="$CATKIN_ENV_HOOK_WORKSPACE${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
esac
