# Merge the shards of skyaero-dispersion (run after it completes; see k8s-dispersion-job.yaml).
apiVersion: batch/v1
kind: Job
metadata:
  name: skyaero-dispersion-merge
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/skyaero:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              skyaero dispersion merge /results/shard-*.runs.csv
              -o /results/study.xlsx --json /results/study.json
          resources:
            requests: { cpu: "1", memory: 128Mi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: skyaero-results }
