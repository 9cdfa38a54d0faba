"""File formats: bounded, safe YAML; the model and structure files; parameter paths."""
