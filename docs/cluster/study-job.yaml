# A study as a Kubernetes Indexed Job: each pod runs one shard. `--shard auto` reads
# JOB_COMPLETION_INDEX (set by Kubernetes for Indexed Jobs) and JOB_COMPLETIONS (set below
# to the same number as `completions`; Kubernetes does not pass it to the pod).
#
#   kubectl apply -f docs/cluster/study-job.yaml
#   kubectl wait --for=condition=complete job/evomotion-study --timeout=24h
#   # then, with the volume mounted anywhere:
#   npm run experiment -- merge /results/big/shard-* --out /results/big
#
# The image is a build of this repository (the same commit on every pod); /results is a
# shared volume. A failed pod is retried by the Job (backoffLimitPerIndex); a re-run shard
# writes the same files.
apiVersion: batch/v1
kind: Job
metadata:
  name: evomotion-study
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.org/evomotion:COMMIT
          workingDir: /app
          command: ["bash", "-c"]
          args:
            - >-
              npm run --silent experiment -- --workers 4 --shard auto --quiet
              --out "/results/big/shard-$((JOB_COMPLETION_INDEX + 1))"
          env:
            - name: JOB_COMPLETIONS
              value: "16"
          resources:
            requests: { cpu: "4", memory: 2Gi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: evomotion-results }
