"""Files in and out: YAML sources with their places (yamlsrc), overrides files (setfile),
atomic writes (atomic) and traces (trace). Imports nothing of the project above it."""
