nc: 2
names:
  - stop
  - 'no_entry'
