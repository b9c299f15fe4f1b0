a: &a [*a]
name: x
#set stack.controller.k_angle=2
#set props[0].x_m=1
