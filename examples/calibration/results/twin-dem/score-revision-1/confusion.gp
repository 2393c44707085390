set terminal svg size 900,600 noenhanced font "sans,11"
set output "confusion.svg"
set title "Twin suite: truth against verdict"
set xtics ("none" 0, "base-roughness" 1, "base-roughness+stiffness" 2, "capillary" 3, "rolling-epsd" 4, "not-identifiable" 5) rotate by -35 left
set ytics ("decoy" 0, "none" 1, "base-roughness" 2, "psd" 3, "psd+base-roughness" 4, "capillary+plasticity" 5, "stiffness" 6, "plasticity" 7, "psd+rolling-epsd" 8)
set xrange [-0.5:5.5]
set yrange [-0.5:8.5] reverse
set palette defined (0 "white", 1 "#2471a3")
set cblabel "cases"
plot "confusion.dat" using 2:1:3 with image notitle, "" using 2:1:(stringcolumn(3) eq "0" ? "" : stringcolumn(3)) with labels notitle
