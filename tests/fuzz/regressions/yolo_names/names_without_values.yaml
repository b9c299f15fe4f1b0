names:
