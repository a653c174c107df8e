# promtool test rules tiltwin-rules.test.yml: each alert fires on what it is
# for, and stays silent on what it is not (ctest prometheus_rules).
rule_files:
  - tiltwin-rules.yml
evaluation_interval: 1s

tests:
  # TIP_IMMINENT is forwarded at once, and only for the vehicle that has it.
  - interval: 1s
    input_series:
      - series: 'tiltwin_alert_active{job="tiltwin-monitor",instance="m:1",vehicle="2",kind="TIP_IMMINENT"}'
        values: '0 0 1 1 0'
      - series: 'tiltwin_alert_active{job="tiltwin-monitor",instance="m:1",vehicle="3",kind="TIP_IMMINENT"}'
        values: '0 0 0 0 0'
    alert_rule_test:
      - eval_time: 1s
        alertname: TiltwinTipImminent
        exp_alerts: []
      - eval_time: 2s
        alertname: TiltwinTipImminent
        exp_alerts:
          - exp_labels: {severity: critical, job: tiltwin-monitor, instance: "m:1", vehicle: "2", kind: TIP_IMMINENT}
            exp_annotations:
              summary: "Vehicle 2 is about to tip over"
              description: "The twin predicts a tip-over of vehicle 2 within its horizon."
      - eval_time: 4s
        alertname: TiltwinTipImminent
        exp_alerts: []

  # TIP_WARNING and DIVERGENCE must hold 5 s: a 3 s blip stays silent.
  - interval: 1s
    input_series:
      - series: 'tiltwin_alert_active{vehicle="1",kind="TIP_WARNING"}'
        values: '1 1 1 0 0 0 0 0 0 0'
      - series: 'tiltwin_alert_active{vehicle="1",kind="DIVERGENCE"}'
        values: '1x10'
    alert_rule_test:
      - eval_time: 6s
        alertname: TiltwinTipWarning
        exp_alerts: []
      - eval_time: 4s
        alertname: TiltwinDivergence
        exp_alerts: []
      - eval_time: 6s
        alertname: TiltwinDivergence
        exp_alerts:
          - exp_labels: {severity: warning, vehicle: "1", kind: DIVERGENCE}
            exp_annotations:
              summary: "The twin of vehicle 1 diverges from the vehicle"

  # Stale plant: from the monitor's alert, or from the data's age alone.
  - interval: 1s
    input_series:
      - series: 'tiltwin_alert_active{vehicle="4",kind="STALE_PLANT"}'
        values: '1x20'
      - series: 'tiltwin_vehicle_data_age_seconds{vehicle="5",source="plant"}'
        values: '0+1x20'
      - series: 'tiltwin_vehicle_data_age_seconds{vehicle="6",source="plant"}'
        values: '0.01x20'
    alert_rule_test:
      - eval_time: 9s
        alertname: TiltwinStalePlant
        exp_alerts: []
      - eval_time: 16s
        alertname: TiltwinStalePlant
        exp_alerts:
          - exp_labels: {severity: warning, vehicle: "4", kind: STALE_PLANT}
            exp_annotations:
              summary: "No fresh state from vehicle 4"
          - exp_labels: {severity: warning, vehicle: "5", source: plant}
            exp_annotations:
              summary: "No fresh state from vehicle 5"

  # Stale twin from the estimate's age; a process that stops answering.
  - interval: 1s
    input_series:
      - series: 'tiltwin_vehicle_data_age_seconds{vehicle="7",source="twin"}'
        values: '0.02x5 10x20'
      - series: 'up{job="tiltwin-twin",instance="t:1"}'
        values: '1x5 0x20'
    alert_rule_test:
      - eval_time: 12s
        alertname: TiltwinStaleTwin
        exp_alerts: []
      - eval_time: 17s
        alertname: TiltwinStaleTwin
        exp_alerts:
          - exp_labels: {severity: warning, vehicle: "7", source: twin}
            exp_annotations:
              summary: "No fresh estimate of vehicle 7: the twin is not keeping up or is down"
      - eval_time: 19s
        alertname: TiltwinProcessDown
        exp_alerts: []
      - eval_time: 21s
        alertname: TiltwinProcessDown
        exp_alerts:
          - exp_labels: {severity: critical, job: tiltwin-twin, instance: "t:1"}
            exp_annotations:
              summary: "tiltwin-twin on t:1 does not answer"

  # A twin rejecting 2 samples/s from 100 s on: the 1-minute rate passes 1/s at 130 s, the alert
  # fires a minute later (not yet at 150 s, at 200 s); 1 in 10 s never does.
  - interval: 1s
    input_series:
      - series: 'tiltwin_twin_samples_rejected_total{instance="t:1",reason="nonfinite"}'
        values: '0x100 2+2x150'
      - series: 'tiltwin_twin_samples_rejected_total{instance="t:1",reason="quaternion"}'
        values: '0+0.1x200'
    alert_rule_test:
      - eval_time: 150s
        alertname: TiltwinTwinRejectingSamples
        exp_alerts: []
      - eval_time: 200s
        alertname: TiltwinTwinRejectingSamples
        exp_alerts:
          - exp_labels: {severity: warning, instance: "t:1", reason: nonfinite}
            exp_annotations:
              summary: "The twin rejects nonfinite samples (2/s)"

  # A twin skipping 5 states/s from 100 s on: the 1-minute rate passes 1/s at
  # 112 s, the alert fires two minutes later (not yet at 200 s, at 240 s); a
  # twin that skipped 2000 states in its first second (a whole fleet arriving
  # at once) and none after never does.
  - interval: 1s
    input_series:
      - series: 'tiltwin_twin_samples_skipped_total{instance="t:1"}'
        values: '0x100 5+5x200'
      - series: 'tiltwin_twin_samples_skipped_total{instance="t:2"}'
        values: '0 2000x300'
    alert_rule_test:
      - eval_time: 200s
        alertname: TiltwinTwinFallingBehind
        exp_alerts: []
      - eval_time: 240s
        alertname: TiltwinTwinFallingBehind
        exp_alerts:
          - exp_labels: {severity: warning, instance: "t:1"}
            exp_annotations:
              summary: "The twin on t:1 skips 5 states/s: its fleet outgrows it"
      - eval_time: 60s
        alertname: TiltwinTwinFallingBehind
        exp_alerts: []
      - eval_time: 90s
        alertname: TiltwinTwinFallingBehind
        exp_alerts: []

  # A worker hung from 10 s on fires at 40 s, not at 30 s; one hung for 5 s
  # (a stall the watchdog outlives) never does.
  - interval: 1s
    input_series:
      - series: 'tiltwin_twin_workers_hung{instance="t:1"}'
        values: '0x10 1x60'
      - series: 'tiltwin_twin_workers_hung{instance="t:2"}'
        values: '0x10 1x5 0x55'
    alert_rule_test:
      - eval_time: 30s
        alertname: TiltwinTwinWorkerHung
        exp_alerts: []
      - eval_time: 41s
        alertname: TiltwinTwinWorkerHung
        exp_alerts:
          - exp_labels: {severity: warning, instance: "t:1"}
            exp_annotations:
              summary: "1 worker thread(s) of the twin on t:1 hang"

  # A second primary from 10 s to 40 s fires at 20 s (not at 19 s) on both
  # twins; one present for 5 s (a restart's overlap) never does.
  - interval: 1s
    input_series:
      - series: 'tiltwin_twin_shard_conflicts{instance="t:1"}'
        values: '0x10 1x30 0x20'
      - series: 'tiltwin_twin_shard_conflicts{instance="t:2"}'
        values: '0x10 1x5 0x45'
    alert_rule_test:
      - eval_time: 19s
        alertname: TiltwinShardConflict
        exp_alerts: []
      - eval_time: 21s
        alertname: TiltwinShardConflict
        exp_alerts:
          - exp_labels: {severity: warning, instance: "t:1"}
            exp_annotations:
              summary: "The twin on t:1 shares its vehicles with 1 twin(s) at its own strength: check --shard and --standby"
      - eval_time: 55s
        alertname: TiltwinShardConflict
        exp_alerts: []

  # A standby that sees its shard's 60 buckets without a primary from 10 s
  # on fires at 40 s, not at 39 s; a primary back after 20 s (a restart and
  # its warm-up) never lets it fire.
  - interval: 1s
    input_series:
      - series: 'tiltwin_twin_buckets_without_primary{instance="s:1"}'
        values: '0x10 60x60'
      - series: 'tiltwin_twin_buckets_without_primary{instance="s:2"}'
        values: '0x10 60x20 0x40'
    alert_rule_test:
      - eval_time: 39s
        alertname: TiltwinShardWithoutPrimary
        exp_alerts: []
      - eval_time: 41s
        alertname: TiltwinShardWithoutPrimary
        exp_alerts:
          - exp_labels: {severity: warning, instance: "s:1"}
            exp_annotations:
              summary: "60 of 120 vehicle buckets have no primary twin (seen by s:1): served by a standby, or by nobody"
