# monitor/: tiltwin-monitor, alerts from predictions against what the plant did.
