name: t
closed: false
closed: true
