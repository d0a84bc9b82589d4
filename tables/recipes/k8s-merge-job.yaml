# The merge after tables/recipes/k8s-indexed-job.yaml completed (docs/sharded-baking.md): one
# pod reads every tally and writes the table and its EXR beside them. If a shard is missing or
# from another bake, merge exits 2 naming it and writes nothing.
apiVersion: batch/v1
kind: Job
metadata:
  name: bssrdf-mc-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/bssrdf-bake:0.1.0
          command:
            - sh
            - -c
            - >-
              exec bssrdf-bake merge /shards/part-*.tally
              -o /shards/mc-eta1.33.bssrdf --exr /shards/mc-eta1.33.exr
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: bssrdf-shards
