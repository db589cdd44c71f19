"""`mrbench report`: the paper's figures and a summary with statistics, rebuilt from runs/ alone.

What computes (no prose): `aggregate` reads a store; `measures` is the one table of measures
every figure, section and verdict reads; `stats`, `collisions`, `recount`, `retests` and
`stages` compute from it and from the trials' tables; `verdicts` turns measures into verdict
objects; `figures` and `worlds.figure` draw; `settings` holds conf/report/paper.yaml.

Where the prose is, one document each: `summary` writes summary.md, its own sections around
the tables `stages` builds and the sections `screen`, `worlds`, `reasons` and `variants`
hand it as markdown lines; `confirm` and `passes` write plan_tests.md (frozen with the plan,
docs/preregistration.md); `fresh_seeds` writes against_exploratory.md; `compare` writes
`mrbench compare`'s table.
"""
