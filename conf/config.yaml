# benchmr's primary config: one run = one scenario (env + robot), one planner with one steer function, one
# smoother, one objective, one time limit and one seed. Every group option is one YAML file in conf/<group>/;
# the file name is the public name (planner=rrt_star). Units: metres, radians, seconds.
defaults:
  - env: random_indoor
  - robot: car
  - planner: rrt_star
  - steer: reeds_shepp
  - smoother: none
  - objective: path_length
  - override hydra/sweeper: benchmr
  - override hydra/launcher: benchmr
  - override hydra/job_logging: none   # no app.log: benchmr logs nothing through logging (records and lines)
  - _self_

seed: 0                    # drives the environment generator (env.seed) and the planner's sampling
time_limit: 1.0            # s, the planner's budget
motion_check_step: null    # m between collision checks along a motion while planning; null: the environment's
                           # default (a tenth of a grid cell; half the resolution, 0.1 m, in polygon worlds)
goal_tolerance:            # a path is exact when its last pose is this close to the goal
  position: 0.1            # m
  heading: 0.1             # rad
isolation:                 # each run's components, planning and evaluation run in a forked child, killed
  grace: 5.0               #   when the planner has not returned after time_limit + grace + grace_fraction *
  grace_fraction: 0.5      #   time_limit seconds (s; building and checking the components count here)
  post_limit: 60.0         # s for smoothing and evaluating after the planner returned (then: error, not timeout)
  memory_limit: auto       # GiB of address space per run; auto: 80 % of the machine's memory / workers; null: none

experiment:               # set by an experiment file in sweeps/ (part of the run id: bump the version to re-run)
  name: null
  version: null

claims: []                # an experiment file's claims of the paper, tested by the report (benchmr/report/claims.py);
                           #   not part of the run id: editing a claim re-runs nothing

# How a run is executed, not what it computes: left out of the run id.
control:
  seeds: null              # a list of seeds to run one after the other in this job (one record each)
  runs: 1                  # without seeds: run this many seeds, counted up from `seed`, in this job
  skip_existing: true      # skip a run whose record (same run id) already exists
  quiet: false             # no per-run summary line
  part: null               # set by the sweeper: "i/n" runs every n-th seed of the job from the i-th (both cores busy)
  reuse_process: true      # runs of benchmr's own components share one process per job, reseeded per run (no
                           # fork per run); false: a fresh fork for every run (plug-ins always get one)
  data_dirs: []            # folders data files (maps, images, SVGs, primitives) may lie in besides the working
                           # directory and benchmr's shipped data: command line only (a config file that sets it
                           # is refused), e.g. control.data_dirs=[/data/maps]
show:                      # benchmr-show: where to write the scenario picture (null: scenario.png in the output folder)
  output: null
report:                    # what the report stage draws at the end of a sweep (null: every figure that applies)
  figures: null

hydra:                     # sweeps run on benchmr's workers, one per core (hydra.launcher.n_jobs=N to change;
                           # hydra/launcher=joblib for Hydra's, hydra/launcher=slurm for a Slurm cluster)
  help:
    app_name: benchmr
    header: |
      benchmr: one motion-planning benchmark run, written as a record; with -m, a sweep of them.
        benchmr env=random_indoor robot=car planner=rrt_star steer=reeds_shepp time_limit=2 seed=3
        benchmr -m planner=rrt,rrt_star steer=dubins,reeds_shepp control.seeds=[0,1,2]
        benchmr -m +sweep=quickstart            (an experiment file from sweeps/)
        benchmr -m +sweep=quickstart --dry-run  (its jobs, runs and CPU-hours; nothing runs)
      Records land in outputs/; benchmr-report SWEEP_DIR redraws a sweep's figures (see README.md).
    footer: |
      Run-control keys (not part of a run's identity): control.seeds, control.runs, control.skip_existing,
      control.quiet, control.reuse_process, control.data_dirs, report.figures, show.output,
      hydra.launcher.n_jobs; and an experiment file's claims.
  hydra_logging:
    root:
      level: WARNING       # benchmr prints its own plan and progress lines instead of one line per job
  run:
    dir: outputs/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}-${hydra.runtime.choices.planner}-${hydra.runtime.choices.steer}
  sweep:
    dir: outputs/sweeps/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:
        kv_sep: "="
        item_sep: ","
        exclude_keys: [sweep, control.seeds, control.runs, control.skip_existing, control.quiet, control.part, control.reuse_process, control.data_dirs, report.figures, show.output,
                       hydra.launcher.n_jobs]
