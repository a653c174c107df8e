# Alert rules for a tiltwin site (docs/http.md says why each threshold).
# The monitor decides what is dangerous (its alerts have their own holds and
# hysteresis); these rules forward its verdicts to the control room, and add
# what only Prometheus can see: a process that stopped answering, a twin
# that keeps refusing samples. Unit tests: tiltwin-rules.test.yml
# (promtool test rules tiltwin-rules.test.yml).
groups:
  - name: tiltwin
    rules:
      # A tipping vehicle: the monitor's TIP_IMMINENT, at once (it comes
      # 0.2 to 2 s before the tip: no time for a `for`).
      - alert: TiltwinTipImminent
        expr: tiltwin_alert_active{kind="TIP_IMMINENT"} == 1
        labels:
          severity: critical
        annotations:
          summary: "Vehicle {{ $labels.vehicle }} is about to tip over"
          description: "The twin predicts a tip-over of vehicle {{ $labels.vehicle }} within its horizon."
      # Low stability margin: TIP_WARNING held for 5 s (a warning that comes
      # and goes with every bump is the monitor's console's business).
      - alert: TiltwinTipWarning
        expr: tiltwin_alert_active{kind="TIP_WARNING"} == 1
        for: 5s
        labels:
          severity: warning
        annotations:
          summary: "Vehicle {{ $labels.vehicle }} runs with a low stability margin"
      # The twin's predictions no longer match what the vehicle does (a
      # sensor fault, an unmodelled load): its predictions cannot be trusted.
      - alert: TiltwinDivergence
        expr: tiltwin_alert_active{kind="DIVERGENCE"} == 1
        for: 5s
        labels:
          severity: warning
        annotations:
          summary: "The twin of vehicle {{ $labels.vehicle }} diverges from the vehicle"
      # A stale plant or twin: the monitor's STALE alert held 10 s, or the
      # vehicle's data older than 5 s (an alert the monitor could not raise).
      - alert: TiltwinStalePlant
        expr: tiltwin_alert_active{kind="STALE_PLANT"} == 1 or tiltwin_vehicle_data_age_seconds{source="plant"} > 5
        for: 10s
        labels:
          severity: warning
        annotations:
          summary: "No fresh state from vehicle {{ $labels.vehicle }}"
      - alert: TiltwinStaleTwin
        expr: tiltwin_alert_active{kind="STALE_TWIN"} == 1 or tiltwin_vehicle_data_age_seconds{source="twin"} > 5
        for: 10s
        labels:
          severity: warning
        annotations:
          summary: "No fresh estimate of vehicle {{ $labels.vehicle }}: the twin is not keeping up or is down"
      # A tiltwin process that does not answer its scrape is as stale as it gets.
      - alert: TiltwinProcessDown
        expr: up{job=~"tiltwin-.*"} == 0
        for: 15s
        labels:
          severity: critical
        annotations:
          summary: "{{ $labels.job }} on {{ $labels.instance }} does not answer"
      # A twin rejecting samples: more than 1 a second for a minute is a
      # sensor or a plant gone wrong, not the odd bad sample (those are
      # counted and logged once).
      - alert: TiltwinTwinRejectingSamples
        expr: sum by (instance, reason) (rate(tiltwin_twin_samples_rejected_total[1m])) > 1
        for: 1m
        labels:
          severity: warning
        annotations:
          summary: "The twin rejects {{ $labels.reason }} samples ({{ $value | humanize }}/s)"
      # A twin that keeps skipping states (a vehicle's newest state replaced
      # in its reader before the twin took the last) serves its fleet late:
      # more than 1 a second for two minutes is a fleet grown past what the
      # twin can serve; add a shard (docs/twin.md). The burst of a whole
      # fleet arriving at once, a restart or a stall, passes in seconds.
      - alert: TiltwinTwinFallingBehind
        expr: sum by (instance) (rate(tiltwin_twin_samples_skipped_total[1m])) > 1
        for: 2m
        labels:
          severity: warning
        annotations:
          summary: "The twin on {{ $labels.instance }} skips {{ $value | humanize }} states/s: its fleet outgrows it"
      # A worker thread of a twin that hangs: its vehicles' estimates come
      # from the standby, and systemd's watchdog, no longer fed, restarts the
      # twin; for half a minute without that, no standby may be covering it.
      - alert: TiltwinTwinWorkerHung
        expr: max by (instance) (tiltwin_twin_workers_hung) > 0
        for: 30s
        labels:
          severity: warning
        annotations:
          summary: "{{ $value }} worker thread(s) of the twin on {{ $labels.instance }} hang"
      # Two twins serving the same vehicles at the same ownership strength
      # (two primaries, or two standbys, of one shard: a --shard or
      # --standby mistake). Readers keep one stream per vehicle by GUID, so
      # nothing goes dark, but a failover no longer goes where it should.
      # Each of the two reports it; held 10 s, past a restart's overlap.
      - alert: TiltwinShardConflict
        expr: max by (instance) (tiltwin_twin_shard_conflicts) > 0
        for: 10s
        labels:
          severity: warning
        annotations:
          summary: "The twin on {{ $labels.instance }} shares its vehicles with {{ $value }} twin(s) at its own strength: check --shard and --standby"
      # Vehicle buckets no primary twin serves, as some twin sees the fleet:
      # a shard left to its standby (its primary is down) or to nobody (no
      # twin configured for it: its vehicles' STALE_TWIN alerts say so too).
      # A primary's restart and warm-up take seconds: held 30 s.
      - alert: TiltwinShardWithoutPrimary
        expr: max by (instance) (tiltwin_twin_buckets_without_primary) > 0
        for: 30s
        labels:
          severity: warning
        annotations:
          summary: "{{ $value }} of 120 vehicle buckets have no primary twin (seen by {{ $labels.instance }}): served by a standby, or by nobody"
