"""The run store: one folder per trial (tables, checkpoints, locks), progress, the archive."""
