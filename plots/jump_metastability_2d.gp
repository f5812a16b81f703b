# Figures of jump_metastability_2d (thesis figs. 4.2, 4.3, 4.5, 4.6, 4.7, 2.13b, 4.10).
# Usage: gnuplot -e "dir='build/cases/jump_metastability_2d/ci'" plots/jump_metastability_2d.gp
if (!exists("dir")) dir = 'build/cases/jump_metastability_2d/ci'
set datafile separator "\t"
set datafile commentschars "#"
set termoption noenhanced

stats dir.'/profiles.tsv' using 4 nooutput
blocks = STATS_blocks - 1  # one block per sustained theta (stats counts the empty block after the last)
thetas = system("awk -F'\t' '!/^#/ && NF > 1 {print $1 + 0}' ".dir."/profiles.tsv | uniq | tr '\n' ' '")
# The theta_c the settling fit used (settling_theta_c: the sweep's bracket; older results: the flux fit's), and its t0 and p.
result(key) = system("awk -F'\t' '$1 == \"".key."\" {print $2}' ".dir."/results.tsv")
tc = result("settling_theta_c") ne "" ? real(result("settling_theta_c")) : (result("theta_c_fit") ne "" ? real(result("theta_c_fit")) : real(result("theta_c")))
has_p = result("p") ne "" && result("p") ne "nan"
if (has_p) { p = real(result("p")); t0 = real(result("t0_s")) }

do for [term in "pngcairo svg"] {
  ext = (term eq "svg") ? "svg" : "png"
  if (term eq "svg") { set terminal svg size 800,560 dynamic } else { set terminal pngcairo size 800,560 }
  set termoption noenhanced

  # fig. 4.2: flux series
  set output dir.'/flux_series.'.ext
  set title "q~(t) (thesis fig. 4.2)"; set xlabel "t (s)"; set ylabel "q~"; set key top left
  files = system('ls '.dir.'/series/theta_0.0[0-9]*[0-9].tsv '.dir.'/series/theta_0.1*[0-9].tsv 2>/dev/null | grep -v perturbed')
  plot for [f in files] f using 1:2 with lines title f[strstrt(f,"theta_")+6:strstrt(f,".tsv")-1]

  # fig. 4.5: saturated flux vs theta; the thesis' fit for comparison
  set output dir.'/saturated_flux.'.ext
  set title "saturated flux (thesis fig. 4.5: q~ = 0.01 + 1.52 (theta - 0.048) theta^1/2)"
  set xlabel "theta"; set ylabel "q~"; set key top left
  thesis(x) = x >= 0.048 ? 0.01 + 1.52*(x-0.048)*sqrt(x) : 0
  plot dir.'/saturated_flux.tsv' using (strcol(6) eq "sweep" ? $1 : NaN):2:3 with yerrorbars pt 7 title "ours (A = L_x W)", \
       '' using (strcol(6) eq "sweep" ? $1 : NaN):4 with points pt 6 title "ours (A = 50 x 7.5 D^2)", \
       '' using (strcol(6) eq "grains" ? $1 : NaN):2:3 with yerrorbars pt 5 title "1000 grains (fig. 4.3)", \
       [0.02:0.45] thesis(x) with lines dt 2 title "thesis fit"

  # fig. 4.6: the metastable window, with and without perturbations (c = 0.2 per second)
  set output dir.'/metastable.'.ext
  set title "metastable window (thesis fig. 4.6): flux over the last half of each run"
  set xlabel "theta"; set ylabel "q~"; set key top left; set logscale y; set yrange [1e-6:*]
  plot dir.'/saturated_flux.tsv' using (strcol(6) eq "sweep" && $2 > 0 ? $1 : NaN):2 with linespoints pt 7 title "sweep (saturated)", \
       dir.'/metastable.tsv' using ($2 == 1 ? $1 : NaN):($5 > 0 ? $5 : 1e-6) with points pt 9 ps 1.5 title "perturbed", \
       '' using ($2 == 0 ? $1 : NaN):($5 > 0 ? $5 : 1e-6) with points pt 4 ps 1.5 title "unperturbed (1e-6: stopped)"
  unset logscale y; unset yrange

  # fig. 4.7: mean settling time below theta_c, and the fit t_s = t0 (theta/(theta_c - theta))^p
  set output dir.'/settling.'.ext
  set title sprintf("settling times (thesis fig. 4.7, p ~ 1.5); theta_c = %.4g", tc)
  set xlabel "theta / (theta_c - theta)"; set ylabel "mean settling time (s)"; set key top left
  set logscale xy
  if (has_p) {
    plot dir.'/settling.tsv' using ($1 < tc ? $1/(tc-$1) : NaN):2:3 with yerrorbars pt 7 title "ours (censored runs count at the limit)", \
         t0*x**p with lines title sprintf("fit: t0 = %.3g s, p = %.2f", t0, p)
  } else {
    plot dir.'/settling.tsv' using ($1 < tc ? $1/(tc-$1) : NaN):2:3 with yerrorbars pt 7 title "ours (no fit: fewer than two uncensored theta)"
  }
  unset logscale xy

  # figs. 2.13b, 4.10: wind and momentum-transfer profiles
  set output dir.'/wind_profiles.'.ext
  set title "modified wind profiles (Bagnold focus, thesis: ~0.5 cm above the bed)"
  set xlabel "u (m/s)"; set ylabel "height above bed (cm)"; set key bottom right; set yrange [0:2]
  plot for [b=0:blocks-1] dir.'/profiles.tsv' index b using 4:($3*0.02) with lines title "theta ".word(thetas, b+1)
  unset yrange
  set output dir.'/momentum_transfer.'.ext
  set title "momentum transfer from the wind (thesis fig. 4.10)"
  set xlabel "momentum transfer (N/m^3)"; set ylabel "height above bed (D)"; set yrange [-2:40]
  set key top right
  plot for [b=0:blocks-1] dir.'/profiles.tsv' index b using 5:3 with lines title "theta ".word(thetas, b+1)
  unset yrange
}
