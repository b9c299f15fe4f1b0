set terminal pngcairo size 900,460 font 'Sans,11'
if (!exists("outfile")) outfile = 'success_by_gap.png'
set output outfile
set title 'Parking sweep: 100 runs, success (parked, exited, no contact) and declined by gap'
set datafile separator ','
set style data histogram
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set yrange [0:115]
set ylabel 'runs (%)'
set xlabel 'gap between the neighbours (car lengths of 0.40 m)'
set grid ytics
set key top left
plot 'success_by_gap.csv' using 4:xticlabels(sprintf("%.1f-%.1f\n(n=%d)", $1, $2, $3)) skip 1 lc rgb '#2ca02c' title 'parked and exited, 0 contacts', \
     '' using 5 skip 1 lc rgb '#7f7f7f' title 'declined, drove on'
