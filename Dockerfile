# The telasto image of docker-compose.yml: the package installed from this checkout (the browser app of frontend/,
# uPlot included, and the example studies are package data, so no npm step), the numba kernels compiled into the
# image's cache, a non-root user.
FROM python:3.11-slim

# Exudyn's extension links libGL and libX11 (its OpenGL renderer is never opened here); numba may use libgomp.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libgl1 libx11-6 libgomp1 \
    && rm -rf /var/lib/apt/lists/*

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    NUMBA_CACHE_DIR=/var/cache/telasto/numba \
    TELASTO_STORAGE_DIR=/data

WORKDIR /src
COPY pyproject.toml setup.py MANIFEST.in README.md LICENSE ./
COPY backend backend
COPY jobs jobs
COPY frontend frontend
COPY examples examples
RUN pip install /src && rm -rf /src

RUN useradd --create-home --uid 1000 telasto \
    && mkdir -p /data /var/cache/telasto/numba \
    && chown -R telasto /data /var/cache/telasto
USER telasto
WORKDIR /data

# Compile the track and snow kernels once, as the user who runs them: the first job of a new container does not
# pay numba's compile time (tens of seconds).
RUN python -m telasto.sim.track_kernel && python -m telasto.sim.sample_kernel && python -m telasto.sim.vehicle.snow_kernel

EXPOSE 8000
CMD ["telasto", "serve", "--host", "0.0.0.0", "--port", "8000"]
