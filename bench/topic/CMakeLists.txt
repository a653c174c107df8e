# bench/topic: tiltwin-topic's recorder under the fleet load (bench_record.sh
# drives tiltwin-topic, tw_loadgen and ddsperf; nothing to build here).
