/*
 * The Embree 3 half of the ray-rate comparison (scripts/embree_rays.py builds and runs it; see
 * embree_rays.rs beside it for the manylight half). Reads a manylight ray dump
 * (crates/render/src/accel/raydump.rs: magic "MLRAYS01", u32 triangle count, u32 ray count,
 * 9 f32 per triangle, 7 f32 + u32 kind per ray), builds one Embree triangle geometry from the
 * triangles and traces each ray, single thread, with rtcIntersect1 (kind 0, closest hit) or
 * rtcOccluded1 (kind 1), each kind timed separately as the median of RUNS passes, in thread CPU
 * time.
 *
 * Usage: embree_rays FILE.rays [robust] [high]
 *   robust: RTC_SCENE_FLAG_ROBUST (watertight-style edge handling, as manylight's test);
 *   high:   RTC_BUILD_QUALITY_HIGH (the SAH builder with spatial splits).
 * Prints one line: "embree FILE tris=N closest=N occluded=N closest_mrays=X occluded_mrays=Y
 * closest_hits=N occluded_hits=N sum_t=X build_s=X flags=...".
 *
 * Build: cc -O2 embree_rays.c -lembree3 -o embree_rays
 */
#include <embree3/rtcore.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RUNS 5

typedef struct {
    float org[3], dir[3], t_max;
    uint32_t kind;
} DumpRay;

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* CPU time of the calling thread: the tracing loops are timed by it, as in embree_rays.rs, so
 * other processes on a shared machine count against neither side. */
static double thread_cpu(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v) {
    qsort(v, RUNS, sizeof(double), cmp_double);
    return v[RUNS / 2];
}

static void fail(const char *what, const char *path) {
    fprintf(stderr, "embree_rays: %s: %s\n", path, what);
    exit(1);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: embree_rays FILE.rays [robust] [high]\n");
        return 2;
    }
    const char *path = argv[1];
    int robust = 0, high = 0;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "robust")) robust = 1;
        else if (!strcmp(argv[i], "high")) high = 1;
        else fail("unknown option", argv[i]);
    }
    FILE *f = fopen(path, "rb");
    if (!f) fail("cannot open", path);
    char magic[8];
    uint32_t counts[2];
    if (fread(magic, 1, 8, f) != 8 || memcmp(magic, "MLRAYS01", 8) ||
        fread(counts, 4, 2, f) != 2)
        fail("not a manylight ray dump", path);
    size_t nt = counts[0], nr = counts[1];
    /* Embree reads vertex buffers in 16-byte loads: one float of padding after the last. */
    float *verts = malloc((nt * 9 + 1) * sizeof(float));
    unsigned *index = malloc(nt * 3 * sizeof(unsigned));
    DumpRay *rays = malloc(nr * sizeof(DumpRay));
    if (!verts || !index || !rays) fail("out of memory", path);
    if (fread(verts, sizeof(float), nt * 9, f) != nt * 9 ||
        fread(rays, sizeof(DumpRay), nr, f) != nr)
        fail("short file", path);
    fclose(f);
    verts[nt * 9] = 0.0f;
    for (size_t i = 0; i < nt * 3; i++) index[i] = (unsigned)i;

    RTCDevice device = rtcNewDevice(NULL);
    if (!device) fail("rtcNewDevice failed", path);
    double t0 = now();
    RTCScene scene = rtcNewScene(device);
    if (robust) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, high ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (high) rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, verts, 0,
                               3 * sizeof(float), nt * 3);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, index, 0,
                               3 * sizeof(unsigned), nt);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    double build_s = now() - t0;
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) fail("Embree build failed", path);

    size_t n_closest = 0, n_occluded = 0;
    for (size_t i = 0; i < nr; i++) {
        if (rays[i].kind == 0) n_closest++;
        else n_occluded++;
    }
    struct RTCIntersectContext ctx;
    double rates[RUNS];
    size_t closest_hits = 0, occluded_hits = 0;
    double sum_t = 0.0;
    for (int run = 0; run < RUNS; run++) {
        size_t hits = 0;
        double sum = 0.0;
        double start = thread_cpu();
        for (size_t i = 0; i < nr; i++) {
            const DumpRay *r = &rays[i];
            if (r->kind != 0) continue;
            struct RTCRayHit rh;
            rh.ray.org_x = r->org[0];
            rh.ray.org_y = r->org[1];
            rh.ray.org_z = r->org[2];
            rh.ray.dir_x = r->dir[0];
            rh.ray.dir_y = r->dir[1];
            rh.ray.dir_z = r->dir[2];
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = r->t_max;
            rh.ray.time = 0.0f;
            rh.ray.mask = 0xffffffffu;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcInitIntersectContext(&ctx);
            rtcIntersect1(scene, &ctx, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                hits++;
                sum += rh.ray.tfar;
            }
        }
        rates[run] = n_closest / (thread_cpu() - start) / 1e6;
        closest_hits = hits;
        sum_t = sum;
    }
    double closest_mrays = median(rates);
    for (int run = 0; run < RUNS; run++) {
        size_t hits = 0;
        double start = thread_cpu();
        for (size_t i = 0; i < nr; i++) {
            const DumpRay *r = &rays[i];
            if (r->kind != 1) continue;
            struct RTCRay ray;
            ray.org_x = r->org[0];
            ray.org_y = r->org[1];
            ray.org_z = r->org[2];
            ray.dir_x = r->dir[0];
            ray.dir_y = r->dir[1];
            ray.dir_z = r->dir[2];
            ray.tnear = 0.0f;
            ray.tfar = r->t_max;
            ray.time = 0.0f;
            ray.mask = 0xffffffffu;
            ray.id = 0;
            ray.flags = 0;
            rtcInitIntersectContext(&ctx);
            rtcOccluded1(scene, &ctx, &ray);
            hits += ray.tfar == -INFINITY;
        }
        rates[run] = n_occluded / (thread_cpu() - start) / 1e6;
        occluded_hits = hits;
    }
    double occluded_mrays = median(rates);
    printf("embree %s tris=%zu closest=%zu occluded=%zu closest_mrays=%.4f occluded_mrays=%.4f "
           "closest_hits=%zu occluded_hits=%zu sum_t=%.6e build_s=%.4f flags=%s%s\n",
           path, nt, n_closest, n_occluded, closest_mrays, occluded_mrays, closest_hits,
           occluded_hits, sum_t, build_s, robust ? "robust," : "", high ? "high" : "medium");
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    free(verts);
    free(index);
    free(rays);
    return 0;
}
