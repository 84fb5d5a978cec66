# ribo-master and ribo-worker in one image, and ribo-worker alone in a smaller one: built on
# Debian 12, run on Debian 12 slim as an unprivileged user. From the checkout:
#   docker build -f deploy/container/Dockerfile -t ribo:latest .
#   docker build -f deploy/container/Dockerfile --target worker -t ribo-worker:latest .
# (podman build takes the same arguments.) Masters and workers must run the same build: fitness
# is compared bit for bit across processes. Both images carry the one ribo-worker binary, built
# once in the build-worker stage; build them from the same checkout.
#
# Behind a proxy that re-signs TLS (a company's, say), the build's npm step needs that proxy's CA.
# Give it as a build secret, which is mounted for that step alone and kept out of every layer:
#   docker build --secret id=ca-certificates,src=/etc/ssl/certs/ca-certificates.crt ...

# The compiler and the libraries both programs build with (the "build" part of the list).
FROM debian:12 AS build-base
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && awk '!/^#/ && $2 == "build" { print $1 }' /tmp/debian-packages.txt \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*

# ribo-worker, without the master (RIBO_BUILD_MASTER=OFF). Only the sources it builds from are
# copied, so that a change elsewhere (docs, tests, master/) keeps this stage's layers.
FROM build-base AS build-worker
COPY CMakeLists.txt LICENSE /src/
COPY proto /src/proto
COPY common /src/common
COPY worker /src/worker
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIBO_WERROR=ON \
      -DRIBO_BUILD_MASTER=OFF -DRIBO_BUILD_TESTS=OFF -DRIBO_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target ribo-worker \
 && mkdir /out && strip --strip-debug -o /out/ribo-worker /build/worker/ribo-worker

# ribo-master in the same build tree: the "master" part of the list is added, the worker's
# objects are reused as they are.
FROM build-base AS build
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && awk '!/^#/ && $2 == "master" { print $1 }' /tmp/debian-packages.txt \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build-worker /src /src
COPY --from=build-worker /build /build
COPY --from=build-worker /out /out
COPY master /src/master
COPY deploy/claims /src/deploy/claims
COPY deploy/sweeps /src/deploy/sweeps
RUN --mount=type=secret,id=ca-certificates \
    if [ -f /run/secrets/ca-certificates ]; then \
      export NODE_EXTRA_CA_CERTS=/run/secrets/ca-certificates; \
    fi \
 && cmake -S /src -B /build -DRIBO_BUILD_MASTER=ON \
 && cmake --build /build --target ribo-master \
 && strip --strip-debug -o /out/ribo-master /build/master/ribo-master \
 && cp /build/master/report-viewer.js /out/

FROM debian:12-slim AS worker
# The shared libraries ribo-worker links.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libode8 libzmq5 libprotobuf32 libspdlog1.10 libfmt9 \
      libprometheus-cpp-core1.0 libcivetweb1 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --create-home ribo
COPY --from=build-worker /out/ribo-worker /usr/local/bin/
USER 10001:10001
WORKDIR /data
CMD ["ribo-worker", "--help"]

# The default image (the last stage): both programs.
FROM debian:12-slim AS full
# The shared libraries the two binaries link (their own dependencies come with them), and
# gnuplot, which `ribo-master report` runs.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libode8 libzmq5 libprotobuf32 libspdlog1.10 libfmt9 \
      libtcmalloc-minimal4 libprometheus-cpp-core1.0 libcivetweb1 libsqlite3-0 gnuplot-nox \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --create-home ribo
# What ribo-master finds beside itself: ribo-worker, the report's viewer and the claims file
# (the same layout as `cmake --install`).
COPY --from=build /out/ribo-master /out/report-viewer.js /out/ribo-worker /usr/local/bin/
COPY --from=build /src/deploy/claims/ribosomal-robots.txtpb /usr/local/bin/claims/
COPY --from=build /src/deploy/sweeps /usr/local/share/ribo/sweeps
USER 10001:10001
WORKDIR /data
# The master listens here (give --bind tcp://0.0.0.0:5555 with keys).
EXPOSE 5555
CMD ["ribo-master", "--help"]
