"""mrbench."""
