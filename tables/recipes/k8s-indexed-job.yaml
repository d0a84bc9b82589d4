# One shard of a sharded Monte Carlo bake per completion index of a Kubernetes Indexed Job
# (docs/sharded-baking.md). N = completions; shard K = JOB_COMPLETION_INDEX (0-based).
#
#   kubectl apply -f tables/recipes/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/bssrdf-mc-shards
#   kubectl apply -f tables/recipes/k8s-merge-job.yaml
#
# The image must hold bssrdf-bake on PATH (e.g. FROM rust, cargo install --path generator);
# the PVC must be ReadWriteMany so every pod and the merge job see the tallies. Keep N (below,
# twice) and the bake options the same in both files.
apiVersion: batch/v1
kind: Job
metadata:
  name: bssrdf-mc-shards
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 32
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/bssrdf-bake:0.1.0
          env:
            - name: SHARDS
              value: "16"
          command:
            - sh
            - -c
            - >-
              exec bssrdf-bake bake --model mc --eta 1.33 --mc-photons-log2 24
              --threads 4 --quiet
              --shard "${JOB_COMPLETION_INDEX}/${SHARDS}"
              -o "/shards/part-${JOB_COMPLETION_INDEX}.tally"
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: bssrdf-shards
