# A skyaero dispersion study as a Kubernetes Indexed Job: pod i flies shard i of 8
# (JOB_COMPLETION_INDEX), all writing to one shared volume; then the merge Job combines them.
#   kubectl apply -f scripts/cluster/k8s-dispersion-job.yaml
#   kubectl wait --for=condition=complete job/skyaero-dispersion --timeout=1h
#   kubectl apply -f scripts/cluster/k8s-dispersion-merge.yaml
# Needs: an image with the skyaero binary and the input files under /study (build one from the
# repository: `cargo build --release`, copy target/release/skyaero, samples/), and a
# ReadWriteMany PersistentVolumeClaim named skyaero-results. Keep completions and SHARDS equal.
apiVersion: batch/v1
kind: Job
metadata:
  name: skyaero-dispersion
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/skyaero:latest
          env:
            - name: SHARDS
              value: "8"
            - name: RUNS
              value: "1000000"
            - name: SEED
              value: "1"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              skyaero dispersion /study/manual-single-stage.xlsx
              --uncertainties /study/manual-uncertainties.toml
              --runs "$RUNS" --seed "$SEED" -j 2
              --shard "$JOB_COMPLETION_INDEX/$SHARDS"
              -o "/results/shard-$JOB_COMPLETION_INDEX.xlsx"
          resources:
            requests: { cpu: "2", memory: 128Mi }
            limits: { cpu: "2", memory: 256Mi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: skyaero-results }
