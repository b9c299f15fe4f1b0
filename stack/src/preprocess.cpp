// preprocess: filled in by its issue
