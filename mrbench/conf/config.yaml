# "SPEC §1" (the paper's numbers) and "SPEC §2" (our defaults where it is silent): docs/assumptions.md
# mrbench primary config: `mrbench run [OVERRIDES…]` composes it with Hydra; each group
# below is one axis of variation. Experiments (conf/experiment/) are diffs on it.
defaults:
  - arena: ring
  - robots: paper
  - reward: paper
  - camera: raycast    # camera=pybullet: the reference renderer (≥ 99.5 % the same pixels; 2–4× slower per world, 11–21× on an evaluation's 10 worlds in the benches of reports/dev/)
  - agent: dqn
  - curriculum: none
  - world: paper       # the paper's rules where the first world contradicted its text (conf/world/); first: results/curriculum/'s
  - _self_
  - override hydra/launcher: joblib   # n_jobs -1: one trial process per core

seed: 0
device: cpu       # torch device of the learners: cpu or cuda
threads: 1        # torch threads per trial (one trial per core beats one trial on two)

train:
  steps: 30000    # SPEC §2: three-robot training steps (curriculum stage 1 comes on top)
  window: 500     # §4.2: training metrics per this many steps (Fig. 6)
  eval_every: 500 # §4.1: after the warm-up and then every this many steps, an evaluation
  eval_runs: 10   # §4.1: test runs per evaluation

# The test run of §4.1 (SPEC §2 for the jitter).
test:
  max_steps: 500          # a test run ends at the first collision or after this many steps
  jitter_xy: 0.02         # m, uniform ±, applied to each start point
  jitter_yaw_deg: 3.0     # deg, uniform ±
  heading: clockwise      # the way the test runs start round the ring (§4.1: "all robots move
                          # in clockwise"); counterclockwise turns each start pose by 180°
                          # (`mrbench retest`: how a trained trial drives the other way round)

# Where and how trials are stored (runs/<experiment>/<condition>/seed=<k>/). Not part of
# a trial's identity: changing these never makes a folder's config differ.
run:
  experiment: default     # experiment files set their own name
  dir: runs
  checkpoint_every: 2500  # steps; a multiple of train.window
  fresh: false            # true: start an existing trial folder over
  progress_every: 10.0    # seconds between progress lines on stderr (0: none)
  record_every: 10        # recording.rrd: every n-th training step (0: no recording)
  peak_every: 1000        # steps between samples of the matmul peak, ≈ 0.1 s each (meta.json; 0: none)
  stop_at: null           # environment step at which to checkpoint and stop, to resume later (null: the end)
  other_code: false       # true: resume a trial with code other than what trained it, recorded in meta.json

hydra:
  job:
    chdir: false
  run:
    dir: outputs/${run.experiment}/${now:%Y-%m-%d_%H-%M-%S}_${pid:}   # one folder per command
  sweep:
    dir: outputs/multirun/${run.experiment}/${now:%Y-%m-%d_%H-%M-%S}_${pid:}
    subdir: ${hydra.job.num}
  callbacks:
    summary:
      _target_: mrbench.run.progress.SweepSummary
  help:
    app_name: mrbench run
    header: |
      mrbench run: train and evaluate trials (one seed of one condition each) into runs/.
      The paper: `mrbench run +experiment=paper_world`; a quick look: `+experiment=smoke`.
    template: |
      ${hydra.help.header}
      == Configuration groups ==
      Compose your configuration from those groups (group=option)

      ${mrbench_groups:}

      == Config ==
      Override anything in the config (foo.bar=value)

      $CONFIG

      ${hydra.help.footer}
