names: {0: stop, 1: 'traffic_light_red', 2: "one way"}
