// control: filled in by its issue
