# Worst-case stack per function from gcc's -fcallgraph-info=su files (one
# .ci per translation unit; each node carries the -fstack-usage frame).
#   awk -f target/stack.awk -v roots="bt_eval bt_invert" build/.../*.ci
# For each root: its own frame, and the deepest path through the library's
# own functions (sum of frames along the call chain).  Callees outside the
# library (libm, libgcc soft-float helpers, memcpy ...) have no frame in
# these files; they are listed so the reader knows what the sum leaves out.
# A frame gcc calls "dynamic" without "bounded" (alloca, VLA) or a call
# cycle makes the bound unknown; both are reported and fail the run
# ("dynamic,bounded" is still a bound: gcc's number covers it).

/^node: / {
  title = field($0, "title")
  label = field($0, "label")
  if (match(label, /[0-9]+ bytes \([a-z,]+\)/)) {
    s = substr(label, RSTART, RLENGTH)
    split(s, w, " ")
    own[title] = w[1] + 0
    kind[title] = w[3]
    gsub(/[()]/, "", kind[title])
    name[title] = label
    sub(/\\n.*/, "", name[title])
  }
  next
}
/^edge: / {
  a = field($0, "sourcename"); b = field($0, "targetname")
  if (!((a SUBSEP b) in seen)) { seen[a, b] = 1; callees[a] = callees[a] " " b }
  next
}

function field(line, key,    i, rest) {
  i = index(line, key ": \"")
  if (i == 0) return ""
  rest = substr(line, i + length(key) + 3)
  return substr(rest, 1, index(rest, "\"") - 1)
}

# Deepest own-library path from f; fills best_path[f] and the set ext[].
function depth(f,    n, c, i, d, m, p) {
  if (f in memo) return memo[f]
  if (f in onstack) { bad = bad " cycle:" f; return 0 }
  if (!(f in own)) { ext[f] = 1; return 0 }
  if (kind[f] != "static" && kind[f] !~ /bounded/) bad = bad " " kind[f] ":" f
  onstack[f] = 1
  m = 0; p = ""
  n = split(callees[f], c, " ")
  for (i = 1; i <= n; i++) {
    d = depth(c[i])
    if (c[i] in own && d > m) { m = d; p = best_path[c[i]] }
  }
  delete onstack[f]
  best_path[f] = name[f] (p != "" ? " > " p : "")
  memo[f] = own[f] + m
  return memo[f]
}

END {
  n = split(roots, r, " ")
  status = 0
  for (i = 1; i <= n; i++) {
    f = r[i]
    if (!(f in own)) { printf "  %-16s not found in the call graph\n", f; status = 1; continue }
    for (k in ext) delete ext[k]
    bad = ""
    total = depth(f)
    xs = ""
    for (k in ext) xs = xs " " k
    nx = split(xs, xa, " ")
    # sort the external names for a stable listing
    for (a = 1; a <= nx; a++) for (b = a + 1; b <= nx; b++) if (xa[b] < xa[a]) { t = xa[a]; xa[a] = xa[b]; xa[b] = t }
    xs = ""
    for (a = 1; a <= nx; a++) xs = xs (a > 1 ? " " : "") xa[a]
    printf "  %-16s own %4d B   deepest path %4d B: %s\n", f, own[f], total, best_path[f]
    if (detail && xs != "") printf "  %-16s + outside the library: %s\n", "", xs
    if (bad != "") { printf "  %-16s UNBOUNDED:%s\n", "", bad; status = 1 }
    # memo is per root only for the external set; frames are the same
    for (k in memo) delete memo[k]
  }
  exit status
}
