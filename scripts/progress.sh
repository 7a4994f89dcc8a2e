# Progress lines for the install and build scripts (sourced, not run).

# make_progress NAME LOG: copies make's output (stdin) to LOG and prints, on stderr, one line
# when compiling starts and one per 10 % of make's "[ NN%]" counter after that. An up-to-date
# build prints nothing.
make_progress()
{
  tee "$2" | awk -v name="$1" -v logfile="$2" '
    /^\[ *[0-9]+%\]/ {
      p = $0; sub(/^\[ */, "", p); sub(/%.*/, "", p); p += 0
      if (!started) {
        if ($0 !~ /^\[ *[0-9]+%\] (Building|Linking)/) next
        started = 1; next_p = p - p % 10 + 10
        printf "%s: compiling (full log: %s)\n", name, logfile; fflush()
      } else if (p >= next_p) {
        printf "%s: %d %%\n", name, p - p % 10; fflush()
        next_p = p - p % 10 + 10
      }
    }' >&2
}

# apt_progress NAME LOG: reads apt-get's output with -o APT::Status-Fd=1 (stdin); appends the
# ordinary lines to LOG and prints, on stderr, one line per 10 % of the download and of the
# unpacking and configuring.
apt_progress()
{
  awk -v name="$1" -v logfile="$2" '
    /^(dlstatus|pmstatus):/ {
      split($0, f, ":"); p = int(f[3] + 0)
      stage = ($0 ~ /^dlstatus:/) ? "download" : "unpack and configure"
      if (!(stage in next_p)) next_p[stage] = 0
      if (p >= next_p[stage]) {
        printf "%s: %s %d %%\n", name, stage, p - p % 10; fflush()
        next_p[stage] = p - p % 10 + 10
      }
      next
    }
    { print >> logfile }' >&2
}
