set terminal svg size 900,600 noenhanced font "sans,11"
set output "confusion.svg"
set title "Twin suite: truth against verdict"
set xtics ("none" 0, "psd" 1, "stiffness" 2, "plasticity" 3, "not-identifiable" 4, "rolling-epsd" 5) rotate by -35 left
set ytics ("psd" 0, "decoy" 1, "rolling-epsd+stiffness" 2, "none" 3, "stiffness" 4, "plasticity" 5, "capillary" 6, "base-roughness" 7, "rolling-epsd" 8, "plasticity+stiffness" 9)
set xrange [-0.5:5.5]
set yrange [-0.5:9.5] reverse
set palette defined (0 "white", 1 "#2471a3")
set cblabel "cases"
plot "confusion.dat" using 2:1:3 with image notitle, "" using 2:1:(stringcolumn(3) eq "0" ? "" : stringcolumn(3)) with labels notitle
