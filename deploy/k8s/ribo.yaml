# ribo on Kubernetes: the master as a Job (output on a persistent volume, restarted pods resume),
# a Service in front of it, and the workers as a Deployment to scale. Keys come from two Secrets
# (see README.md); the sweep file from a ConfigMap (here deploy/sweeps/quick.txtpb, as a test
# checks; put your own there). Apply with: kubectl apply -f ribo.yaml
apiVersion: v1
kind: ConfigMap
metadata:
  name: ribo-sweep
data:
  sweep.txtpb: |
    # A small sweep that finishes in a few minutes on a 2-core laptop and checks two of the paper's
    # claims at a reduced budget (deploy/claims/ribosomal-robots.txtpb): the 60-segment ribbons with
    # a motor every 10, 15 and 30 segments, with the folding collision rule on and off (Fig. 5's
    # dip at x15 and Fig. 7). 4 runs each, 15 generations of 30 robots (the paper: 40 runs, 500
    # generations of 100). deploy/sweeps/repro.txtpb checks every claim, in about 3 hours.
    #   ribo-master run deploy/sweeps/quick.txtpb --out out/quick
    name: "quick"
    base_seed: 1
    generations: 15
    runs_per_treatment: 4
    defaults {
      neat { population_size: 30 }
    }
    treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
    treatment { name: "60x15" ribbon { segments: 60 motor_spacing: 15 } }
    treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
    treatment { name: "60x10-off" ribbon { segments: 60 motor_spacing: 10 collision_mode: COLLISIONS_OFF } }
    treatment { name: "60x15-off" ribbon { segments: 60 motor_spacing: 15 collision_mode: COLLISIONS_OFF } }
    treatment { name: "60x30-off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ribo-out
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ribo-master
spec:
  # Each retry resumes from the checkpoints. What counts is a crash or a lost node; bad input
  # fails the Job at once, and an eviction or preemption (SIGTERM, exit 143) is not counted.
  backoffLimit: 20
  podFailurePolicy:
    rules:
      - action: FailJob  # Exit 2: a bad sweep file or option, which no retry mends.
        onExitCodes:
          containerName: master
          operator: In
          values: [2]
      - action: Ignore  # Evicted, preempted or drained: the next pod resumes.
        onPodConditions:
          - type: DisruptionTarget
  template:
    metadata:
      labels:
        app: ribo-master
      annotations:  # For a Prometheus that discovers pods by these (a common convention).
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
    spec:
      restartPolicy: Never  # Retries are new pods, which podFailurePolicy can judge.
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # The volume and the key files are readable by the ribo group.
      containers:
        - name: master
          image: ribo:latest
          # The first pod runs the sweep; a later one resumes it (--resume-if-exists).
          command: ["ribo-master"]
          args: ["run", "/config/sweep.txtpb", "--out", "/out/sweep", "--resume-if-exists",
                 "--bind", "tcp://0.0.0.0:5555", "--quiet",
                 "--curve-secret", "/keys/master.key", "--authorized-keys", "/keys/authorized",
                 "--metrics-bind", "0.0.0.0:9464", "--dashboard"]
          ports:
            - name: workers
              containerPort: 5555
            # Prometheus metrics, /healthz, /readyz, and the dashboard at /
            # (kubectl port-forward job/ribo-master 9464, then http://localhost:9464/).
            - name: metrics
              containerPort: 9464
          # Ready once the sweep is loaded and listening; restarted (a new pod, which resumes)
          # when its loop has not turned for 60 s (--health-stale-s) or it does not answer.
          readinessProbe:
            httpGet: { path: /readyz, port: metrics }
            periodSeconds: 5
          livenessProbe:
            httpGet: { path: /healthz, port: metrics }
            initialDelaySeconds: 30
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: out
              mountPath: /out
            - name: sweep
              mountPath: /config
              readOnly: true
            - name: keys
              mountPath: /keys
              readOnly: true
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: ribo-out
        - name: sweep
          configMap:
            name: ribo-sweep
        - name: keys
          secret:
            secretName: ribo-master-keys
            defaultMode: 0440
            items:
              - key: master.key
                path: master.key
              - key: worker.pub
                path: authorized/worker.pub
---
apiVersion: v1
kind: Service
metadata:
  name: ribo-master
spec:
  selector:
    app: ribo-master
  ports:
    - name: workers
      port: 5555
      targetPort: workers
    - name: metrics
      port: 9464
      targetPort: metrics
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: ribo-worker
spec:
  replicas: 4  # kubectl scale deployment/ribo-worker --replicas=N; one worker per core.
  selector:
    matchLabels:
      app: ribo-worker
  template:
    metadata:
      labels:
        app: ribo-worker
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9465"
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: worker
          image: ribo:latest
          command: ["ribo-worker"]
          args:
            - --connect
            - tcp://ribo-master:5555
            - --curve-secret
            - /keys/worker.key
            - --master-key
            - /keys/master.pub
            - --metrics-bind
            - 0.0.0.0:9465
            # A Deployment's workers outlive a sweep: they wait for the next master.
            - --wait-for-next-sweep
          ports:
            - name: metrics  # Prometheus metrics, /healthz and /readyz (welcomed by a master).
              containerPort: 9465
          # Restarted when its loop has not turned for 60 s (--health-stale-s), as a hung worker.
          livenessProbe:
            httpGet: { path: /healthz, port: metrics }
            initialDelaySeconds: 10
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "1"
          volumeMounts:
            - name: keys
              mountPath: /keys
              readOnly: true
      volumes:
        - name: keys
          secret:
            secretName: ribo-worker-keys
            defaultMode: 0440
            items:
              - key: worker.key
                path: worker.key
              - key: master.pub
                path: master.pub
