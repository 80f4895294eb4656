# A shoal sweep as a Kubernetes Indexed Job: pod k (0-based, JOB_COMPLETION_INDEX) runs shard
# k + 1 of 8, and every shard writes its own records file into one shared volume. Kubernetes
# does not tell a pod how many completions there are, so the count is given to shoal with
# --shard-count (keep it equal to `completions`). When the job is done:
#
#   kubectl run summarize --rm -it --image=<your image> -- shoal summarize /data/sweeps/my-sweep
#
# Build the image from a release binary (`cargo build --release -p shoal-cli`, the baseline
# x86-64 build, which runs on every node) and the sweep's scenario files.
apiVersion: batch/v1
kind: Job
metadata:
  name: shoal-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: registry.example/shoal:latest
          command:
            - shoal
            - sweep
            - /data/sweeps/my-sweep.ron
            - --out
            - /data/sweeps/my-sweep
            - --shard-count
            - "8"
            - --jobs
            - "4"
          resources:
            requests:
              cpu: "4"
              memory: 1Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: shoal-data
