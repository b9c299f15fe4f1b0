name: x
#set props[99999999999].x_m=1
