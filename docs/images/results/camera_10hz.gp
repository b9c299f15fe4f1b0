# 10 Hz camera, paper_fig8 course
# regenerate: cd <this folder> && gnuplot camera_10hz.gp
set terminal pngcairo size 1100,520 enhanced font 'Sans,11'
if (!exists("outfile")) outfile = "camera_10hz.png"
set output outfile
set datafile separator ','
set title "10 Hz camera, paper_fig8 course" noenhanced
set xlabel "time (s)" noenhanced
set ylabel "distance from midline (cm)" noenhanced
set grid lc rgb '#dddddd'
set key outside bottom center horizontal
set object 1 rect from 0.01, graph 0 to 16.57, graph 1 fc rgb "#b7e4b0" fs solid 0.35 noborder behind
set label 2 "straight" at 8.29, graph 0.96 center font 'Sans,9' tc rgb '#555555'
set object 2 rect from 16.58, graph 0 to 25.56, graph 1 fc rgb "#9ecae1" fs solid 0.35 noborder behind
set label 3 "left curve" at 21.07, graph 0.96 center font 'Sans,9' tc rgb '#555555'
set object 3 rect from 25.57, graph 0 to 30, graph 1 fc rgb "#b7e4b0" fs solid 0.35 noborder behind
set label 4 "straight" at 27.785, graph 0.96 center font 'Sans,9' tc rgb '#555555'
set arrow from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#888888' dt 2
plot "fused/timeseries.csv" using (column("t_s")):(column("lateral_m")*100) with lines lw 1.8 lc rgb "#1f77b4" title "10 Hz camera, fused with IMU + encoder" noenhanced, \
     "vision/timeseries.csv" using (column("t_s")):(column("lateral_m")*100) with lines lw 1.8 lc rgb "#d62728" title "10 Hz camera, vision alone" noenhanced
