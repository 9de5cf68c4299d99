# Helpers shared by the alternated benchmark scripts (benches/speed.sh, benches/engine-options.sh);
# sourced, with $tmp set to the caller's scratch directory.

# The LAMMPS anchor (../shared/peers/lammps_chains.py) needs `pip install lammps numpy` and
# Debian's libmpich12; have_lammps is "yes" when it can run.
anchor=../shared/peers/lammps_chains.py
have_lammps=no
python3 -c "import lammps" 2>/dev/null && [ -f "$anchor" ] && have_lammps=yes

# lammps_row REPEAT CSV: appends the anchor's bot-steps per second (64 chains of 7, 20000
# steps, 1 thread) as row "lammps,lammps-64x7,REPEAT,RATE" when the anchor can run.
lammps_row() {
  [ "$have_lammps" = yes ] || return 0
  rate=$(LD_LIBRARY_PATH="$HOME/mpilink" python3 "$anchor" 64 7 20000 1 | sed -n 's/.*bot_steps_per_s=//p')
  echo "lammps,lammps-64x7,$1,$rate" >> "$2"
}

# ensemble_rate BIN SWEEP_FILE SEEDS: `ensemble run` on 1 thread, in bot-steps per CPU second
# (the closing line's bot-steps over the process's user time).
ensemble_rate() {
  rm -rf "$tmp/e"
  /usr/bin/time -f "%U" -o "$tmp/t" "$1" ensemble run "$2" --seeds "$3" \
    --threads 1 --out "$tmp/e" > "$tmp/log" 2>&1
  steps=$(grep -o '[0-9.e+]* bot-steps in' "$tmp/log" | tail -1 | awk '{print $1}')
  python3 -c "print(f'{float(\"$steps\") / float(\"$(cat "$tmp/t")\"):.4e}')"
}
