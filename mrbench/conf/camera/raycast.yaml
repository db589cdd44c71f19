# The pybullet camera's model, ray-cast in float32 torch for every robot of every world in one
# call; tests/test_raycast.py holds it to >= 99.5 % pixel agreement with `pybullet`.
defaults:
  - pybullet
  - _self_
backend: raycast
