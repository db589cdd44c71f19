"""The multi-agent environment: the PettingZoo ParallelEnv, its reward and its spaces."""
