# Prometheus scrape configuration for one tiltwin site: the twin and the
# monitor, each started with --http (the ports `make demo` uses; change them
# to yours). Check with: promtool check config prometheus.yml
global:
  # Alerts that matter last seconds before a tip-over: scrape every second.
  scrape_interval: 1s
  evaluation_interval: 1s

rule_files:
  - tiltwin-rules.yml

scrape_configs:
  - job_name: tiltwin-twin
    static_configs:
      - targets: ["127.0.0.1:9471"]
  - job_name: tiltwin-monitor
    static_configs:
      - targets: ["127.0.0.1:9472"]
