# §4.1: three robots; one moves at half the speed of the other two.
defaults:
  - _body
  - _self_
agents:       # agent name → speed factor (scales translation and rotation, SPEC §2)
  slow: 0.5
  fast_1: 1.0
  fast_2: 1.0
