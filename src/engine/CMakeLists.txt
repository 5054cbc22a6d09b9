# (engine: filled in below)
