# Three robots at the same speed: the control for the speed difference of `paper`.
defaults:
  - _body
  - _self_
agents:
  robot_1: 1.0
  robot_2: 1.0
  robot_3: 1.0
