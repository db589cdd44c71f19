"""`mrbench report`: the paper's figures and a summary with statistics, rebuilt from runs/ alone.

What computes (no sentences, only tables, objects and figures): `aggregate` reads a store;
`measures` is the one table of measures every figure and verdict reads (the stage tables
and the frozen plan read the trials' tables: its docstring says why); `stats`,
`collisions`, `recount`, `retests`, `stages`, `screen`, `worlds`, `reasons` and `variants`
compute from it and from the trials' tables; `verdicts` turns measures into verdict objects;
`figures` and `worlds.figure` draw; `settings` holds conf/report/paper.yaml; `build` writes
one experiment's report folder, whole or not at all.

What writes the prose, one module per document: `summary` writes every sentence of
summary.md; `confirm` and `passes` write plan_tests.md (frozen with the plan,
docs/preregistration.md); `fresh_seeds` writes against_exploratory.md; `compare` writes
`mrbench compare`'s table.
"""
