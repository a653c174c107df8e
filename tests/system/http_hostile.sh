#!/bin/bash
# http_hostile.sh PORT SECONDS OUT: a hostile HTTP client for test_http_bad.sh
# (bash for its /dev/tcp): holds 24 idle connections and 24 that sent half a
# request (slowloris), and for SECONDS sends, over and over, a malformed
# request line, an unknown path, a POST, a GET with a body, a huge URL and
# huge headers (and a request line of one word, which libmicrohttpd
# closes without an answer), writing each answer's status line to OUT.
port=$1
secs=$2
out=$3
big=$(head -c 20000 /dev/zero | tr '\0' a)
# The server may close while a request is still being written (it answered
# already): a write error, not a reason to die of SIGPIPE.
trap "" PIPE
for i in $(seq 24); do exec {fd}<>"/dev/tcp/127.0.0.1/$port" || exit 1; done
for i in $(seq 24); do
  exec {fd}<>"/dev/tcp/127.0.0.1/$port" || exit 1
  printf 'GET /metrics HTTP/1.1\r\nHost: x\r\n' >&$fd
done
# raw REQUEST: sends it on a new connection, writes "REQUEST-NAME STATUS" to out.
raw() {
  exec {c}<>"/dev/tcp/127.0.0.1/$port" || { echo "$1 noconnect" >>"$out"; return; }
  printf '%b' "$2" >&$c
  status=$(timeout 3 head -n 1 <&$c | cut -d' ' -f2)
  exec {c}>&-
  echo "$1 ${status:-none}" >>"$out"
}
end=$((SECONDS + secs))
while [ "$SECONDS" -lt "$end" ]; do
  raw garbage 'GARBAGE\r\n\r\n'
  raw malformed 'GET /metrics HTTP/1.1 trailing\r\nHost: x\r\n\r\n'
  raw version 'GET /metrics FOO/1.1\r\n\r\n'
  raw unknown 'GET /no/such/path HTTP/1.1\r\nHost: x\r\n\r\n'
  raw post 'POST /metrics HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\r\nab'
  raw body 'GET /metrics HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello'
  raw longurl "GET /$big HTTP/1.1\r\nHost: x\r\n\r\n"
  raw headers "GET /metrics HTTP/1.1\r\nHost: x\r\nX-Big: $big\r\n\r\n"
done
