// ozz-animation side of the issue-12 table: SamplingJob + LocalToModelJob, ns per joint per sample,
// thread CPU time, median of N repetitions. Same cells and time patterns as bench_sample:
//   seq: t += 1/60 s, wrapping at the clip end, one persistent SamplingJob::Context per instance;
//   rnd: 4096 precomputed uniform random times (same context).
//   1 and 1000 instances (each with its own context, SoA locals and model matrices, random phases).
// Not part of the gltfanim build: bench/peers/build_ozz_bench.sh builds it against a user's ozz tree.
//   ozz_bench [--reps N] [--samples N] [--seq-only] [--json] (LABEL SKELETON.ozz ANIMATION.ozz)...
// (--seq-only skips the random-time cells, which print 0: for instruction counts of playback.)
#include <ozz/animation/runtime/animation.h>
#include <ozz/animation/runtime/local_to_model_job.h>
#include <ozz/animation/runtime/sampling_job.h>
#include <ozz/animation/runtime/skeleton.h>
#include <ozz/base/containers/vector.h>
#include <ozz/base/io/archive.h>
#include <ozz/base/io/stream.h>
#include <ozz/base/maths/simd_math.h>
#include <ozz/base/maths/soa_transform.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <vector>

namespace {

int repeats = 7;
double node_samples = 3e6;
bool json_output = false;
bool seq_only = false; // --seq-only: skip the random-time cells (for instruction counts of playback)
const int kRandomTimes = 4096;
const int kMany = 1000;

double thread_seconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

template <typename T>
bool load_object(const char* path, T* object) {
    ozz::io::File file(path, "rb");
    if (!file.opened()) return false;
    ozz::io::IArchive archive(&file);
    if (!archive.TestTag<T>()) return false;
    archive >> *object;
    return true;
}

struct Instance {
    ozz::animation::SamplingJob::Context context;
    ozz::vector<ozz::math::SoaTransform> locals;
    ozz::vector<ozz::math::Float4x4> models;
    float time = 0.f;
};

struct Asset {
    ozz::animation::Skeleton skeleton;
    ozz::animation::Animation animation;
};

// One frame of one instance.
inline void step(const Asset& a, Instance& in, bool random_times, const float* randoms, unsigned frame,
                 bool with_world) {
    const float duration = a.animation.duration();
    float t = in.time;
    if (random_times) {
        t = randoms[frame % kRandomTimes];
    } else {
        in.time += 1.f / 60.f;
        if (in.time > duration) in.time -= duration;
    }
    ozz::animation::SamplingJob sampling;
    sampling.animation = &a.animation;
    sampling.context = &in.context;
    sampling.ratio = t / duration;
    sampling.output = ozz::make_span(in.locals);
    if (!sampling.Run()) std::abort();
    if (!with_world) return;
    ozz::animation::LocalToModelJob ltm;
    ltm.skeleton = &a.skeleton;
    ltm.input = ozz::make_span(in.locals);
    ltm.output = ozz::make_span(in.models);
    if (!ltm.Run()) std::abort();
}

double measure(const Asset& a, std::vector<std::unique_ptr<Instance>>& instances, int count, bool random_times,
               const float* randoms, bool with_world) {
    const double joints = a.skeleton.num_joints();
    const unsigned frames = unsigned(std::max(2.0, node_samples / (joints * count)));
    std::vector<double> results;
    for (int r = 0; r < repeats; r++) {
        const double start = thread_seconds();
        for (unsigned f = 0; f < frames; f++)
            for (int i = 0; i < count; i++)
                step(a, *instances[size_t(i)], random_times, randoms, f * 131u + unsigned(i), with_world);
        results.push_back((thread_seconds() - start) * 1e9 / (double(frames) * count * joints));
    }
    std::sort(results.begin(), results.end());
    return results[results.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; i++) {
        if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) node_samples = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--json")) json_output = true;
        else if (!std::strcmp(argv[i], "--seq-only")) seq_only = true;
        else {
            std::fprintf(
                stderr,
                "usage: ozz_bench [--reps N] [--samples N] [--seq-only] [--json] (LABEL SKELETON ANIMATION)...\n");
            return 2;
        }
    }
    if ((argc - i) % 3 != 0 || argc == i) {
        std::fprintf(stderr, "expected triples LABEL SKELETON.ozz ANIMATION.ozz\n");
        return 2;
    }
    if (json_output)
        std::printf("{\"bench\":\"ozz_sample\",\"simd\":\"%s\",\"reps\":%d,\"clock\":\"thread_cpu\",\"rows\":[",
                    ozz::math::SimdImplementationName(), repeats);
    else
        std::printf(
            "ozz-animation (%s): ns per joint per sample, median of %d\n\n| %-24s | %6s | %7s | %7s | %7s | %7s "
            "| %7s | %7s | %7s | %7s |\n",
            ozz::math::SimdImplementationName(), repeats, "asset", "joints", "1 seq", "1 seq+w", "1 rnd", "1 rnd+w",
            "1k seq", "1k sq+w", "1k rnd", "1k rd+w");
    std::srand(5);
    for (int row = 0; i < argc; i += 3, row++) {
        Asset a;
        if (!load_object(argv[i + 1], &a.skeleton) || !load_object(argv[i + 2], &a.animation)) {
            std::fprintf(stderr, "cannot load %s / %s\n", argv[i + 1], argv[i + 2]);
            return 1;
        }
        const float duration = a.animation.duration();
        std::vector<float> randoms(kRandomTimes);
        for (float& t : randoms) t = duration * float(double(std::rand()) / RAND_MAX);
        std::vector<std::unique_ptr<Instance>> many;
        for (int k = 0; k < kMany; k++) {
            std::unique_ptr<Instance> in(new Instance);
            in->context.Resize(a.animation.num_tracks());
            in->locals.resize(size_t(a.skeleton.num_soa_joints()));
            in->models.resize(size_t(a.skeleton.num_joints()));
            in->time = duration * float(double(std::rand()) / RAND_MAX);
            many.push_back(std::move(in));
        }
        double v[8];
        for (int m = 0; m < 4; m++) {
            if (seq_only && m >= 2) {
                v[m] = v[4 + m] = 0.0;
                continue;
            }
            v[m] = measure(a, many, 1, m >= 2, randoms.data(), m % 2);
            v[4 + m] = measure(a, many, kMany, m >= 2, randoms.data(), m % 2);
        }
        if (json_output) {
            static const char* const cells[8] = {"1_seq",  "1_seq_world",  "1_rnd",  "1_rnd_world",
                                                 "1k_seq", "1k_seq_world", "1k_rnd", "1k_rnd_world"};
            std::printf("%s\n    {\"asset\":\"%s\",\"nodes\":%d,\"duration_s\":%.3f,\"ns_per_node\":{", row ? "," : "",
                        argv[i], a.skeleton.num_joints(), double(duration));
            for (int m = 0; m < 8; m++) std::printf("%s\"%s\":%.3f", m ? "," : "", cells[m], v[m]);
            std::printf("}}");
        } else {
            std::printf("| %-24s | %6d | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f |\n", argv[i],
                        a.skeleton.num_joints(), v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
        }
        std::fflush(stdout);
    }
    if (json_output) std::printf("\n]}\n");
    return 0;
}
