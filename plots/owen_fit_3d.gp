# Figures of owen_fit_3d (thesis figs. 4.11-4.14).
# Usage: gnuplot -e "dir='build/cases/owen_fit_3d/ci'" plots/owen_fit_3d.gp
if (!exists("dir")) dir = 'build/cases/owen_fit_3d/ci'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced

result(key) = system("awk -F'\t' '$1 == \"".key."\" {print $2}' ".dir."/results.tsv")
has(key) = result(key) ne "" && result(key) ne "nan"
rho_a = 1.174; g = 9.81
owen(u, a0, ut) = u > ut ? a0*rho_a*u**3/g*(1 - ut/u) : 0
if (has("owen_A0")) { a0 = real(result("owen_A0")); ut = real(result("owen_u_tau_m_s")) }
if (has("shields_A")) { as = real(result("shields_A")) }
ut_thesis = 0.1798  # sqrt(0.0073 (s - 1) g D)
thetas(d) = system("awk -F'\t' '!/^#/ && NF > 1 && $1 == ".d." {print $2 + 0}' ".dir."/profiles.tsv | uniq | tr '\n' ' '")

do for [term in "pngcairo svg"] {
  ext = (term eq "svg") ? "svg" : "png"
  if (term eq "svg") { set terminal svg size 800,560 dynamic } else { set terminal pngcairo size 800,560 }
  set termoption noenhanced

  # fig. 4.11: saturated flux against u*, with the thesis' Owen fit and ours
  set output dir.'/saturated_flux.'.ext
  set title "saturated flux in 3D (thesis fig. 4.11: Owen, A0 = 1.18, u_tau = 0.18 m/s)"
  set xlabel "u* (m/s)"; set ylabel "q (kg/(m s))"; set key top left
  if (has("owen_A0")) {
    plot dir.'/saturated_flux.tsv' using 2:3:4 with yerrorbars pt 7 title "ours", \
         [0.15:1.45] owen(x, 1.18, 0.18) with lines dt 2 title "thesis: Owen, A0 = 1.18, u_tau = 0.18 m/s", \
         [0.15:1.45] owen(x, a0, ut) with lines title sprintf("ours: Owen, A0 = %.3g, u_tau = %.3g m/s", a0, ut), \
         [0.15:1.45] owen(x, as, ut_thesis) with lines dt 3 title sprintf("ours: Shields form, A = %.3g at theta_t = 0.0073", as)
  } else {
    plot dir.'/saturated_flux.tsv' using 2:3:4 with yerrorbars pt 7 title "ours (too few sustained runs to fit)", \
         [0.15:1.45] owen(x, 1.18, 0.18) with lines dt 2 title "thesis: Owen, A0 = 1.18, u_tau = 0.18 m/s"
  }

  # fig. 4.12: the jump, q~ against theta near the threshold (log scale: a stopped run is drawn at 1e-5)
  set output dir.'/jump.'.ext
  set title "the jump in 3D (thesis fig. 4.12: at theta = 0.0073); stopped runs at 1e-5"
  set xlabel "theta"; set ylabel "q~"; set logscale xy; set key bottom right; set format xy "%g"
  q_scale = 2650*sqrt(4.427*2e-4**2)  # q~ = q / (rho_s sqrt((s - 1) g D) D)
  if (system("test -f ".dir."/kept_alive.tsv && echo 1") eq "1") {
    plot dir.'/saturated_flux.tsv' using 1:($6 == 1 ? $5 : NaN) with points pt 7 title "sustained", \
         '' using 1:($6 == 0 ? 1e-5 : NaN) with points pt 6 ps 1.5 title "saltation died", \
         dir.'/kept_alive.tsv' using 1:($3 == 1 && $7 == 0 ? $5/q_scale : NaN) with points pt 5 lc rgb "dark-green" title "started at a stronger wind: sustained", \
         '' using 1:($3 == 0 && $7 == 0 ? 1.5e-5 : NaN) with points pt 4 ps 1.5 lc rgb "dark-green" title "started at a stronger wind: died", \
         '' using 1:($3 == 1 && $7 > 0 ? $5/q_scale : NaN) with points pt 9 ps 1.3 lc rgb "dark-orange" title "the same, wind lowered gradually: sustained", \
         '' using 1:($3 == 0 && $7 > 0 ? 2.2e-5 : NaN) with points pt 8 ps 1.5 lc rgb "dark-orange" title "the same, wind lowered gradually: died", \
         [0.0073:0.5] owen(sqrt(x*4.427), 1.18, 0.18)/q_scale with lines dt 2 title "thesis' Owen fit"
  } else {
    plot dir.'/saturated_flux.tsv' using 1:($6 == 1 ? $5 : NaN) with points pt 7 title "sustained", \
         '' using 1:($6 == 0 ? 1e-5 : NaN) with points pt 6 ps 1.5 title "saltation died", \
         [0.0073:0.5] owen(sqrt(x*4.427), 1.18, 0.18)/q_scale with lines dt 2 title "thesis' Owen fit"
  }
  unset logscale xy; set format xy "% h"

  # figs. 4.13, 4.14: concentration and <v_x> profiles against theta, 3D (lines) and 2D (points)
  set output dir.'/concentration.'.ext
  set title "concentration above the bed (thesis fig. 4.13); 2D: points"
  set xlabel "concentration (kg/m^3)"; set ylabel "y - h0 (D)"; set logscale x; set key top right; set yrange [0:*]
  plot for [t in thetas(3)] dir.'/profiles.tsv' using ($1 == 3 && $2 == real(t) && $4 > 0 ? $4 : NaN):3 with lines title "3D theta = ".t, \
       for [t in thetas(2)] dir.'/profiles.tsv' using ($1 == 2 && $2 == real(t) && $4 > 0 ? $4 : NaN):3 with points pt 6 ps 0.5 title "2D theta = ".t
  unset logscale x
  set output dir.'/mean_vx.'.ext
  set title "mean v_x above the bed (thesis fig. 4.14); 2D: points"
  set xlabel "<v_x> (m/s)"; set ylabel "y - h0 (D)"; set key bottom right; set yrange [0:150]
  plot for [t in thetas(3)] dir.'/profiles.tsv' using ($1 == 3 && $2 == real(t) && $4 > 0 ? $5 : NaN):3 with lines title "3D theta = ".t, \
       for [t in thetas(2)] dir.'/profiles.tsv' using ($1 == 2 && $2 == real(t) && $4 > 0 ? $5 : NaN):3 with points pt 6 ps 0.5 title "2D theta = ".t
  unset yrange

  # the saltation layer's summaries against theta, 3D against 2D
  set output dir.'/layer_heights.'.ext
  set title "height of the saltation layer: 99% of its flux below (3D: filled, 2D: open)"
  set xlabel "theta"; set ylabel "top height above h0 (D)"; set key top left
  plot dir.'/layers.tsv' using ($1 == 3 ? $2 : NaN):6 with linespoints pt 7 title "3D", \
       '' using ($1 == 2 ? $2 : NaN):6 with linespoints pt 6 title "2D"
}
