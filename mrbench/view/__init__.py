"""What users look at besides the report: rerun recordings, videos, arena pictures."""
