set terminal svg size 900,560 dynamic noenhanced font "Sans,12" background rgb "white"
set output "pareto.svg"
set datafile separator ","
set title "Pareto chart of standardised effects on repose_angle (t = coefficient / standard error)"
set ylabel "|t-value|"
set style fill solid 0.85 border -1
set boxwidth 0.7
set xtics rotate by -45 nomirror
set grid ytics
set key top right
set xrange [0.4:7.6]
set yrange [0:*]
t_limit = 2.364624251592785
bonferroni = 3.752698242678003
plot "pareto.csv" skip 1 using 1:($5 > 0 ? $4 : 1/0):xtic(2) with boxes lc rgb "#c0504d" title "positive effect", \
     "pareto.csv" skip 1 using 1:($5 < 0 ? $4 : 1/0):xtic(2) with boxes lc rgb "#4f81bd" title "negative effect", \
     t_limit with lines dt 2 lw 1.5 lc rgb "black" title sprintf("t limit (alpha 0.05) %.3f", t_limit), \
     bonferroni with lines dt 3 lw 1.5 lc rgb "#555555" title sprintf("Bonferroni limit %.3f", bonferroni)
