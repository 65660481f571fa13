/* Closest-hit throughput of Embree 4 called natively (rtcIntersect1 per ray, no Python in the
 * loop), on the raw files written by bvh_vs_embree.py. Linked against the libembree4 shipped in
 * the `embreex` wheel; Embree's header is not in the wheel, so the few declarations needed are
 * written out below from the Embree 4 API documentation (rtcore_common.h / rtcore_ray.h).
 *
 * Usage: embree_native VERTICES INDICES RAYS THREADS OUT [REPEATS]
 * THREADS sets both Embree's build threads ("threads=N" device config) and the tracing pthreads.
 * Output format and printed line match the Rust example bvh_throughput. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <time.h>

typedef void *RTCDevice, *RTCScene, *RTCGeometry;
enum { RTC_GEOMETRY_TYPE_TRIANGLE = 0, RTC_BUFFER_TYPE_INDEX = 0, RTC_BUFFER_TYPE_VERTEX = 1 };
enum { RTC_FORMAT_UINT3 = 0x5003, RTC_FORMAT_FLOAT3 = 0x9003 };
#define RTC_INVALID_GEOMETRY_ID ((unsigned)-1)
typedef struct __attribute__((aligned(16))) {
    float org_x, org_y, org_z, tnear, dir_x, dir_y, dir_z, time, tfar;
    unsigned mask, id, flags;
} RTCRay;
typedef struct __attribute__((aligned(16))) {
    float Ng_x, Ng_y, Ng_z, u, v;
    unsigned primID, geomID, instID[1];
    unsigned reserved[4]; /* room for instPrimID in builds with instance arrays */
} RTCHit;
typedef struct __attribute__((aligned(16))) { RTCRay ray; RTCHit hit; } RTCRayHit;
RTCDevice rtcNewDevice(const char *);
RTCScene rtcNewScene(RTCDevice);
RTCGeometry rtcNewGeometry(RTCDevice, int);
void *rtcSetNewGeometryBuffer(RTCGeometry, int, unsigned, int, size_t, size_t);
void rtcCommitGeometry(RTCGeometry);
unsigned rtcAttachGeometry(RTCScene, RTCGeometry);
void rtcReleaseGeometry(RTCGeometry);
void rtcCommitScene(RTCScene);
void rtcIntersect1(RTCScene, RTCRayHit *, void *);

static void *slurp(const char *p, size_t *n) {
    FILE *f = fopen(p, "rb");
    if (!f) { perror(p); exit(1); }
    fseek(f, 0, SEEK_END); *n = (size_t)ftell(f); fseek(f, 0, SEEK_SET);
    void *b = malloc(*n);
    if (fread(b, 1, *n, f) != *n) { perror(p); exit(1); }
    fclose(f);
    return b;
}
static double clk(clockid_t c) { struct timespec t; clock_gettime(c, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static double now(void) { return clk(CLOCK_MONOTONIC); }
static double cpu(void) { return clk(CLOCK_PROCESS_CPUTIME_ID); }

typedef struct { RTCScene s; const float *r; float *t; int32_t *p; size_t a, b; } Job;
static void *trace(void *arg) {
    Job *j = arg;
    for (size_t i = j->a; i < j->b; i++) {
        const float *q = j->r + 6 * i;
        RTCRayHit rh;
        memset(&rh, 0, sizeof rh);
        rh.ray.org_x = q[0]; rh.ray.org_y = q[1]; rh.ray.org_z = q[2];
        rh.ray.dir_x = q[3]; rh.ray.dir_y = q[4]; rh.ray.dir_z = q[5];
        rh.ray.tnear = 0.0f; rh.ray.tfar = INFINITY; rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID; rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(j->s, &rh, NULL);
        int hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        j->t[i] = hit ? rh.ray.tfar : INFINITY;
        j->p[i] = hit ? (int32_t)rh.hit.primID : -1;
    }
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 6) { fprintf(stderr, "usage: embree_native V I R THREADS OUT [REPEATS]\n"); return 2; }
    int threads = atoi(argv[4]), repeats = argc > 6 ? atoi(argv[6]) : 3;
    size_t nv, ni, nr;
    float *v = slurp(argv[1], &nv); uint32_t *ix = slurp(argv[2], &ni); float *r = slurp(argv[3], &nr);
    nv /= 12; ni /= 12; nr /= 24;
    char cfg[64]; snprintf(cfg, sizeof cfg, "threads=%d", threads);
    double t0 = now();
    RTCDevice dev = rtcNewDevice(cfg);
    RTCScene sc = rtcNewScene(dev);
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    /* Embree may read 16 bytes from the last vertex: the buffer it allocates is padded. */
    memcpy(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, nv), v, nv * 12);
    memcpy(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, ni), ix, ni * 12);
    rtcCommitGeometry(g); rtcAttachGeometry(sc, g); rtcReleaseGeometry(g); rtcCommitScene(sc);
    double build = now() - t0;
    float *t = malloc(nr * 4); int32_t *p = malloc(nr * 4);
    pthread_t th[64]; Job jobs[64];
    double best = 1e300, best_cpu = 1e300;
    for (int k = 0; k < repeats; k++) {
        t0 = now();
        double c0 = cpu();
        for (int i = 0; i < threads; i++) {
            jobs[i] = (Job){sc, r, t, p, nr * i / threads, nr * (i + 1) / threads};
            pthread_create(&th[i], NULL, trace, &jobs[i]);
        }
        for (int i = 0; i < threads; i++) pthread_join(th[i], NULL);
        double dt = now() - t0, dc = cpu() - c0;
        if (dt < best) best = dt;
        if (dc < best_cpu) best_cpu = dc;
    }
    FILE *f = fopen(argv[5], "wb");
    for (size_t i = 0; i < nr; i++) { fwrite(&t[i], 4, 1, f); fwrite(&p[i], 4, 1, f); }
    fclose(f);
    printf("threads=%d triangles=%zu rays=%zu build_s=%.3f trace_s=%.4f mrays_per_s=%.3f mrays_per_cpu_s=%.3f\n",
           threads, ni, nr, build, best, nr / best / 1e6, nr / best_cpu / 1e6);
    return 0;
}
