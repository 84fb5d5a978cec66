# ribo-master and ribo-worker in one image: built on Debian 12 with the project's package list,
# run on Debian 12 slim as an unprivileged user. From the checkout:
#   docker build -f deploy/container/Dockerfile -t ribo:latest .
# Masters and workers must run the same build: fitness is compared bit for bit across processes.
# For nodes that only run workers, a smaller image of ribo-worker alone, built without the master
# (RIBO_BUILD_MASTER=OFF: no nodejs, npm or gnuplot) by the same compiler from the same checkout;
# build both images together so that they get the same packages:
#   docker build -f deploy/container/Dockerfile --target worker -t ribo-worker:latest .

FROM debian:12 AS build
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
# Debian's nodejs comes without npm, which the report viewer's build needs (deploy/local/setup.sh
# adds it the same way where it is missing).
RUN apt-get update \
 && grep -v '^#' /tmp/debian-packages.txt | xargs apt-get install -y --no-install-recommends npm \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIBO_WERROR=ON \
      -DRIBO_BUILD_TESTS=OFF -DRIBO_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target ribo-master ribo-worker \
 && strip --strip-debug /build/master/ribo-master /build/worker/ribo-worker

# The worker alone: the build packages but those of the report, and -DRIBO_BUILD_MASTER=OFF.
FROM debian:12 AS build-worker
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && grep -v -x -E '#.*|gnuplot-nox|nodejs|npm|chromium' /tmp/debian-packages.txt \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIBO_WERROR=ON \
      -DRIBO_BUILD_MASTER=OFF -DRIBO_BUILD_TESTS=OFF -DRIBO_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target ribo-worker \
 && strip --strip-debug /build/worker/ribo-worker

FROM debian:12-slim AS worker
# The shared libraries ribo-worker links.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libode8 libzmq5 libprotobuf32 libspdlog1.10 libfmt9 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --create-home ribo
COPY --from=build-worker /build/worker/ribo-worker /usr/local/bin/
USER 10001:10001
WORKDIR /data
CMD ["ribo-worker", "--help"]

# The default image (the last stage): both programs.
FROM debian:12-slim AS full
# The shared libraries the two binaries link (their own dependencies come with them), and
# gnuplot, which `ribo-master report` runs.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libode8 libzmq5 libprotobuf32 libspdlog1.10 libfmt9 \
      libtcmalloc-minimal4 gnuplot-nox \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --create-home ribo
# What ribo-master finds beside itself: ribo-worker, the report's viewer and the claims file
# (the same layout as `cmake --install`).
COPY --from=build /build/master/ribo-master /build/master/report-viewer.js /build/worker/ribo-worker \
     /usr/local/bin/
COPY --from=build /src/deploy/claims/ribosomal-robots.txtpb /usr/local/bin/claims/
COPY --from=build /src/deploy/sweeps /usr/local/share/ribo/sweeps
USER 10001:10001
WORKDIR /data
# The master listens here (give --bind tcp://0.0.0.0:5555 with keys).
EXPOSE 5555
CMD ["ribo-master", "--help"]
