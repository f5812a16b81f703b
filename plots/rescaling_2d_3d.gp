# Figures of rescaling_2d_3d (thesis figs. 4.15-4.17).
# Usage: gnuplot -e "dir='build/cases/rescaling_2d_3d/ci'" plots/rescaling_2d_3d.gp
if (!exists("dir")) dir = 'build/cases/rescaling_2d_3d/ci'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced

result(key) = system("awk -F'\t' '$1 == \"".key."\" {print $2}' ".dir."/results.tsv")
result_or(key, fallback) = (result(key) ne "" && result(key) ne "nan") ? real(result(key)) : fallback
kc = result_or("concentration_factor", 0.62); kv = result_or("mean_vx_factor", 0.79)
es = system("awk -F'\t' '!/^#/ && $1 == \"3d\" {print $2 + 0}' ".dir."/saturated_flux.tsv | sort -u | tr '\n' ' '")

do for [term in "pngcairo svg"] {
  ext = (term eq "svg") ? "svg" : "png"
  if (term eq "svg") { set terminal svg size 800,560 dynamic } else { set terminal pngcairo size 800,560 }
  set termoption noenhanced

  # fig. 4.15a: concentration, 3D and 2D times our factor (and the thesis' 0.62)
  set output dir.'/concentration_rescaled.'.ext
  set title sprintf("concentration (thesis fig. 4.15a): 2D x %.3g (ours), x 0.62 (thesis)", kc)
  set xlabel "concentration (kg/m^3)"; set ylabel "y - h0 (D)"; set logscale x; set yrange [0:*]; set key top right
  plot dir.'/profiles.tsv' using (strcol(1) eq "3d" && $3 > 0 ? $3 : NaN):2 with lines lw 2 title "3D", \
       '' using (strcol(1) eq "2d_disk" && $3 > 0 ? kc*$3 : NaN):2 with points pt 6 title "2D (disk mass) x ours", \
       '' using (strcol(1) eq "2d_disk" && $3 > 0 ? 0.62*$3 : NaN):2 with lines dt 2 title "2D (disk mass) x 0.62", \
       '' using (strcol(1) eq "2d_sphere" && $3 > 0 ? kc*$3 : NaN):2 with points pt 4 ps 0.6 title "2D (sphere mass) x ours (disk)"
  unset logscale x

  # fig. 4.15b: <v_x>, 3D and 2D over our factor (and the thesis' 0.79)
  set output dir.'/mean_vx_rescaled.'.ext
  set title sprintf("mean v_x (thesis fig. 4.15b): 2D / %.3g (ours), / 0.79 (thesis)", kv)
  set xlabel "<v_x> (m/s)"; set ylabel "y - h0 (D)"; set yrange [0:150]; set key bottom right
  plot dir.'/profiles.tsv' using (strcol(1) eq "3d" && $3 > 0 ? $4 : NaN):2 with lines lw 2 title "3D", \
       '' using (strcol(1) eq "2d_disk" && $3 > 0 ? $4/kv : NaN):2 with points pt 6 title "2D (disk mass) / ours", \
       '' using (strcol(1) eq "2d_disk" && $3 > 0 ? $4/0.79 : NaN):2 with lines dt 2 title "2D (disk mass) / 0.79"
  unset yrange

  # figs. 4.16, 4.17: the flux curves, 2D scaled by our flux factor at each e
  set output dir.'/flux_rescaled.'.ext
  set title "saturated flux (thesis figs. 4.16, 4.17): 3D (filled), 2D x the fitted factor (open)"
  set xlabel "theta"; set ylabel "q~"; set key top left; set logscale xy
  plot for [e in es] dir.'/saturated_flux.tsv' using (strcol(1) eq "3d" && $2 == real(e) && $6 == 1 ? $3 : NaN):4:5 with yerrorbars pt 7 title "3D e = ".e, \
       for [e in es] '' using (strcol(1) eq "2d_disk" && $2 == real(e) && $6 == 1 ? $3 : NaN):(result_or("flux_factor_e".e, 1)*$4) with points pt 6 ps 1.5 title sprintf("2D e = %s x %.3g", e, result_or("flux_factor_e".e, NaN))
  unset logscale xy
}
