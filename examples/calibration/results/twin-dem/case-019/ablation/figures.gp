set terminal svg size 900,444 noenhanced font "sans,11"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set key top right
set grid ytics

set output "residuals.svg"
set title "Standardised residuals z by observable"
set ylabel "z"
set xtics rotate by -40 left
set arrow from graph 0, first 2 to graph 1, first 2 nohead dt 2 lc rgb "gray"
set arrow from graph 0, first -2 to graph 1, first -2 nohead dt 2 lc rgb "gray"
plot "residuals.dat" using 2:xtic(1) title "baseline" lc rgb "#c0392b", "" using 3 title "baseline" lc rgb "#2471a3"
unset arrow

set output "ranking.svg"
set title "Candidate ranking: BIC improvement over the baseline"
set ylabel "Delta BIC"
set arrow from graph 0, first 6 to graph 1, first 6 nohead dt 2 lc rgb "gray"
plot "ranking.dat" using 2:xtic(1) notitle lc rgb "#2471a3"
unset arrow

set output "gap.svg"
set title "Gap G before and after (bars: 95 % bootstrap)"
set ylabel "G"
set style histogram errorbars gap 2 lw 1
plot "gap.dat" using 2:3:4:xtic(1) notitle lc rgb "#7d3c98"
