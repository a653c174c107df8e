# http_lib.sh: helpers of the system tests that talk HTTP to the processes
# (sourced after lib.sh): the URL a process printed for its --http 127.0.0.1:0,
# a Prometheus started on a free loopback port, queries through its API.

# http_url VAR FILE: the base URL ("http://127.0.0.1:PORT") printed in FILE
# (a process's stderr) into VAR; waits up to 5 s for it, fails the test without.
http_url() {
  wait_until 5 grep -q 'http://127.0.0.1:[0-9]*' "$2" || fail "no HTTP URL in $2"
  _hu=$(grep -o 'http://127.0.0.1:[0-9]*' "$2" | head -n 1)
  eval "$1=\$_hu"
}

# http_code URL [CURL ARGS...]: the HTTP status of a GET (000: no answer).
http_code() {
  _hc_url=$1
  shift
  curl -s -o /dev/null -w '%{http_code}' --max-time 5 "$@" "$_hc_url"
}

# prom_start CONFIG: a Prometheus (Debian package prometheus) with CONFIG, its
# storage in $WORK/prom-data, on the first free port of a few tried from one
# derived from the domain id; waits until it is ready. Its pid in PROM_PID,
# its URL in PROM_URL; fails the test when none starts.
prom_start() {
  command -v prometheus >/dev/null || fail "prometheus not installed (Debian package prometheus)"
  for _ps_i in 0 1 2 3 4 5 6 7; do
    _ps_port=$((20000 + (SYS_DOMAIN * 97 + $$ + _ps_i * 7919) % 30000))
    ss -Htln "sport = :$_ps_port" 2>/dev/null | grep -q . && continue
    sys_start prometheus prometheus --config.file="$1" --storage.tsdb.path="$WORK/prom-data" \
      --web.listen-address="127.0.0.1:$_ps_port" --log.level=warn
    PROM_PID=$PROC_LAST
    PROM_URL="http://127.0.0.1:$_ps_port"
    if wait_until 15 prom_ready; then
      return 0
    fi
    proc_stop "$PROM_PID"
  done
  fail "no Prometheus would start (see $WORK/prometheus.err)"
}

prom_ready() {
  proc_alive "$PROM_PID" || return 1
  [ "$(http_code "$PROM_URL/-/ready")" = 200 ]
}

# prom_value EXPR: the value of the first sample of an instant query (empty when none).
prom_value() {
  curl -s --max-time 5 -G "$PROM_URL/api/v1/query" --data-urlencode "query=$1" |
    sed -n 's/.*"value":\[[0-9.]*,"\([^"]*\)"\].*/\1/p'
}

# prom_is EXPR VALUE: true when the query's first sample is VALUE.
prom_is() {
  [ "$(prom_value "$1")" = "$2" ]
}
