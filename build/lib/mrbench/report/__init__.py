"""`mrbench report`: the paper's figures and a summary with statistics, rebuilt from runs/ alone."""
