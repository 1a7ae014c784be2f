/* Raw clips: decoded keys equal the accessor values, a clip built from a raw clip samples bit for bit
 * like ga_clip_create (small documents and every corpus asset), edits of a copy change the samples,
 * the public targets match the channels, bad raw tracks are refused, and the runtime memory limits
 * refuse huge zero-filled accessors before allocating. Public API only. */
#include "test_support.h"
#include "rt_fixture.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- an allocator that records the largest request and refuses huge ones ----------------------- */

typedef struct recording {
    size_t largest;
    int live;
} recording;

static void* recording_alloc(void* user, size_t size) {
    recording* r = (recording*)user;
    if (size > r->largest) r->largest = size;
    if (size > ((size_t)64 << 20)) return NULL; /* the old code asked for gigabytes here */
    r->live++;
    return aligned_alloc(16, (size + 15u) & ~(size_t)15u);
}

static void recording_free(void* user, void* ptr) {
    recording* r = (recording*)user;
    if (ptr) r->live--;
    free(ptr);
}

static ga_runtime_options recording_options(recording* r, ts_diags* diags) {
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.allocator.alloc = recording_alloc;
    options.allocator.free = recording_free;
    options.allocator.user = r;
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    return options;
}

/* ---- documents ----------------------------------------------------------------------------------- */

/* Node 0 (mesh with 2 morph targets) and node 1. Channels: 0 translation LINEAR on node 1, 1 rotation
 * LINEAR on node 1 (normalized shorts), 2 weights CUBICSPLINE on node 0, 3 scale STEP on node 0 with
 * other key times, 4 a pointer channel to node 0's translation (a classic translation track). */
static ga_document* mixed_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 0.5f, 1.5f}, step_times[] = {0.25f, 2.0f};
    const float translations[] = {0, 0, 0, 1, 2, 3, -4, 5, 0.5f};
    const short rotations[] = {0, 0, 0, 32767, 0, 23170, 0, 23170, 0, 32767, 0, 0};
    const float weights[] = {0,    0,    1,    0, 0.5f, 0.25f, /* key 0: in, value, out (2 targets) */
                             0.1f, 0.2f, 0.5f, 1, -1,   2,     0.3f, 0.3f, 0, 0, 0, 0};
    const float scales[] = {1, 1, 1, 2, 3, 4};
    int in = rt_floats(b, times, 3, "SCALAR"), t = rt_floats(b, translations, 3, "VEC3");
    int r = rt_accessor(b, rotations, sizeof rotations, 5122, 3, "VEC4", "\"normalized\":true");
    int w = rt_floats(b, weights, 18, "SCALAR"), in2 = rt_floats(b, step_times, 2, "SCALAR");
    int s = rt_floats(b, scales, 2, "VEC3");
    /* A morph target needs an attribute to count (an empty one is EMPTY_ENTITY and no target). */
    int p = rt_floats(b, translations, 3, "VEC3");
    char* rest = ts_format(
        "\"extensionsUsed\":[\"KHR_animation_pointer\"],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{\"POSITION\":%d},"
        "{\"POSITION\":%d}]}]}],"
        "\"nodes\":[{\"mesh\":0,\"children\":[1]},{\"translation\":[7,8,9]}],\"scenes\":[{\"nodes\":[0]}],"
        "\"animations\":[{\"name\":\"mixed\",\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d,\"interpolation\":"
        "\"STEP\"}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
        "{\"sampler\":2,\"target\":{\"node\":0,\"path\":\"weights\"}},"
        "{\"sampler\":3,\"target\":{\"node\":0,\"path\":\"scale\"}},"
        "{\"sampler\":0,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
        "{\"pointer\":\"/nodes/0/"
        "translation\"}}}}]},{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{"
        "\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
        "{\"pointer\":\"/nodes/0/translation\"}}}}]}]",
        p, p, p, in, t, in, r, in, w, in2, s, in, t);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static float* unpack(const ga_document* doc, uint32_t accessor, size_t* count) {
    assert_int_equal(ga_accessor_unpack_floats(doc, accessor, NULL, count), GA_SUCCESS);
    float* out = malloc(*count * sizeof(float) + 1);
    assert_int_equal(ga_accessor_unpack_floats(doc, accessor, out, count), GA_SUCCESS);
    return out;
}

/* ---- round trip ---------------------------------------------------------------------------------- */

static void test_raw_values_equal_accessor_values(void** state) {
    (void)state;
    ga_document* doc = mixed_document();
    ga_raw_clip* raw = NULL;
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    assert_int_equal(ga_raw_clip_create(doc, 0, &options, &raw), GA_SUCCESS);
    if (diags->count != 0) ts_print(diags);
    assert_int_equal(diags->count, 0);
    free(diags);
    assert_string_equal(raw->name.data, "mixed");
    assert_int_equal(raw->name.length, 5);
    assert_int_equal(raw->track_count, 5); /* the pointer to node 0's translation is a translation track */
    assert_true(raw->duration == 2.0f);
    const ga_animation* animation = &doc->animations[0];
    const uint32_t components[] = {3, 4, 2, 3, 3};
    const ga_path paths[] = {GA_PATH_TRANSLATION, GA_PATH_ROTATION, GA_PATH_WEIGHTS, GA_PATH_SCALE,
                             GA_PATH_TRANSLATION};
    const int32_t nodes[] = {1, 1, 0, 0, 0};
    for (uint32_t i = 0; i < raw->track_count; i++) {
        const ga_raw_track* track = &raw->tracks[i];
        const ga_animation_channel* channel = &animation->channels[track->channel];
        const ga_animation_sampler* sampler = &animation->samplers[channel->sampler];
        assert_int_equal(track->channel, i);
        assert_int_equal(track->node, nodes[i]);
        assert_int_equal(track->pointer.length, channel->pointer.length); /* kept for pointer channels */
        if (i == 4) assert_string_equal(track->pointer.data, "/nodes/0/translation");
        assert_int_equal(track->path, paths[i]);
        assert_int_equal(track->interpolation, sampler->interpolation);
        assert_int_equal(track->components, components[i]);
        size_t time_count = 0, value_count = 0;
        float* times = unpack(doc, (uint32_t)sampler->input, &time_count);
        float* values = unpack(doc, (uint32_t)sampler->output, &value_count);
        assert_int_equal(track->key_count, time_count);
        const size_t per_key = track->components * (track->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
        assert_int_equal(value_count, per_key * track->key_count);
        assert_memory_equal(track->times, times, time_count * sizeof(float));
        assert_memory_equal(track->values, values, value_count * sizeof(float));
        free(times);
        free(values);
    }
    assert_true(raw->tracks[1].values[7] == 23170.0f / 32767.0f); /* normalized shorts decoded */
    ga_raw_clip_free(raw);

    /* an animation with only a pointer channel (to a node's translation), a valid empty name */
    assert_int_equal(ga_raw_clip_create(doc, 1, NULL, &raw), GA_SUCCESS);
    assert_int_equal(raw->track_count, 1);
    assert_int_equal(raw->tracks[0].path, GA_PATH_TRANSLATION);
    assert_int_equal(raw->tracks[0].node, 0);
    assert_non_null(raw->name.data);
    assert_string_equal(raw->name.data, "");
    assert_true(raw->duration == 1.5f);
    ga_raw_clip_free(raw);

    assert_int_equal(ga_raw_clip_create(doc, 2, NULL, &raw), GA_ERROR_INVALID_ARGUMENT);
    assert_null(raw);
    assert_int_equal(ga_raw_clip_create(NULL, 0, NULL, &raw), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_raw_clip_create(doc, 0, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_raw_clip_free(NULL);
    ga_document_free(doc);
}

/* Samples both clips at the same times and compares every bank bit for bit. */
static void assert_same_samples(const ga_rig* rig, const ga_clip* a, const ga_clip* b) {
    assert_true(ga_clip_duration(a) == ga_clip_duration(b));
    assert_int_equal(ga_clip_track_count(a), ga_clip_track_count(b));
    ga_pose pa, pb;
    assert_int_equal(ga_pose_create(rig, NULL, &pa), GA_SUCCESS);
    assert_int_equal(ga_pose_create(rig, NULL, &pb), GA_SUCCESS);
    const float duration = ga_clip_duration(a);
    for (int i = -2; i <= 42; i++) {
        const float time = duration * (float)i / 40.0f + (i == 17 ? 1e-3f : 0.0f);
        ga_sample(a, time, NULL, &pa);
        ga_sample(b, time, NULL, &pb);
        for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
            const uint32_t floats = ga_rig_bank_floats(rig, (ga_bank)bank);
            if (floats)
                assert_memory_equal(ga_pose_bank(&pa, (ga_bank)bank), ga_pose_bank(&pb, (ga_bank)bank),
                                    floats * sizeof(float));
        }
    }
    ga_pose_destroy(NULL, &pa);
    ga_pose_destroy(NULL, &pb);
}

static void assert_document_round_trips(const ga_document* doc) {
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_clip* direct = NULL;
        ga_clip* built = NULL;
        ga_raw_clip* raw = NULL;
        ga_raw_clip* copy = NULL;
        assert_int_equal(ga_clip_create(doc, rig, a, NULL, &direct), GA_SUCCESS);
        assert_int_equal(ga_raw_clip_create(doc, a, NULL, &raw), GA_SUCCESS);
        assert_int_equal(ga_raw_clip_copy(raw, NULL, &copy), GA_SUCCESS);
        ga_raw_clip_free(raw); /* the copy stands alone */
        assert_int_equal(ga_clip_create_from_raw(rig, copy, NULL, &built), GA_SUCCESS);
        ga_raw_clip_free(copy);
        assert_same_samples(rig, direct, built);
        ga_clip_free(direct);
        ga_clip_free(built);
    }
    ga_rig_free(rig);
}

static void test_clip_from_raw_samples_like_clip_create(void** state) {
    (void)state;
    ga_document* doc = mixed_document();
    assert_document_round_trips(doc);
    ga_document_free(doc);
}

/* Every corpus asset that loads: ga_clip_create and raw + copy + from_raw sample identically. */
static void test_corpus_round_trips(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    const char* folders[] = {"real", "variants", "play", "pointer"};
    int checked = 0;
    for (size_t f = 0; f < sizeof folders / sizeof folders[0]; f++) {
        char* path = ts_format("%s/%s", ts_corpus_dir(), folders[f]);
        char* command = ts_format("find '%s' -type f \\( -name '*.gltf' -o -name '*.glb' \\) | LC_ALL=C sort", path);
        FILE* list = popen(command, "r");
        assert_non_null(list);
        char line[4096];
        while (fgets(line, sizeof line, list)) {
            line[strcspn(line, "\n")] = '\0';
            ga_document* doc = NULL;
            ga_load_options options;
            memset(&options, 0, sizeof options);
            options.skip_validation = 1;
            if (ga_load_file(&options, line, &doc) != GA_SUCCESS) continue;
            assert_document_round_trips(doc);
            ga_document_free(doc);
            checked++;
        }
        pclose(list);
        free(command);
        free(path);
    }
    assert_true(checked >= 20);
}

/* ---- editing --------------------------------------------------------------------------------------- */

static void test_edited_raw_clip_changes_samples(void** state) {
    (void)state;
    ga_document* doc = mixed_document();
    ga_rig* rig = NULL;
    ga_raw_clip* raw = NULL;
    ga_raw_clip* edited = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_int_equal(ga_raw_clip_create(doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(ga_raw_clip_copy(raw, NULL, &edited), GA_SUCCESS);
    edited->tracks[0].values[3] = 100.0f; /* key 1 (t = 0.5) of the translation: x */
    edited->tracks[3].times[1] = 1.0f;    /* the scale's second key earlier: 2.0 -> 1.0 */
    ga_clip* original = NULL;
    ga_clip* changed = NULL;
    assert_int_equal(ga_clip_create_from_raw(rig, raw, NULL, &original), GA_SUCCESS);
    assert_int_equal(ga_clip_create_from_raw(rig, edited, NULL, &changed), GA_SUCCESS);
    assert_true(raw->tracks[0].values[3] == 1.0f); /* the source is untouched */
    ga_pose pose;
    assert_int_equal(ga_pose_create(rig, NULL, &pose), GA_SUCCESS);
    const uint32_t slot1 = (uint32_t)ga_rig_node_slot(rig, 1), slot0 = (uint32_t)ga_rig_node_slot(rig, 0);
    ga_sample(original, 0.5f, NULL, &pose);
    assert_true(pose.translations[3 * slot1] == 1.0f);
    assert_true(pose.scales[3 * slot0 + 1] == 1.0f);
    ga_sample(changed, 0.5f, NULL, &pose);
    assert_true(pose.translations[3 * slot1] == 100.0f);
    assert_true(pose.translations[3 * slot1 + 1] == 2.0f);
    ga_sample(changed, 1.25f, NULL, &pose); /* STEP: the second key holds from 1.0 now */
    assert_true(pose.scales[3 * slot0 + 1] == 3.0f);
    ga_sample(original, 1.25f, NULL, &pose);
    assert_true(pose.scales[3 * slot0 + 1] == 1.0f);
    /* the duration is kept (2.0 from the input max), not shortened by the edit */
    assert_true(ga_clip_duration(changed) == 2.0f);
    ga_pose_destroy(NULL, &pose);
    ga_clip_free(original);
    ga_clip_free(changed);
    ga_raw_clip_free(raw);
    ga_raw_clip_free(edited);
    ga_rig_free(rig);
    ga_document_free(doc);
}

/* A raw clip built by the caller on the stack, with bad tracks that are reported and left out. */
static void test_caller_built_raw_clip(void** state) {
    (void)state;
    ga_document* doc = mixed_document();
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    float times[] = {0.0f, 1.0f}, bad_times[] = {1.0f, 0.5f};
    float values[] = {1, 2, 3, 4, 5, 6};
    ga_raw_track tracks[5];
    memset(tracks, 0, sizeof tracks);
    for (int i = 0; i < 5; i++) {
        tracks[i].channel = (uint32_t)i;
        tracks[i].node = 1;
        tracks[i].path = GA_PATH_SCALE;
        tracks[i].interpolation = GA_INTERPOLATION_LINEAR;
        tracks[i].key_count = 2;
        tracks[i].components = 3;
        tracks[i].times = times;
        tracks[i].values = values;
    }
    tracks[0].node = 9;               /* no such node */
    tracks[1].times = bad_times;      /* decreasing */
    tracks[2].components = 4;         /* does not fit a scale */
    tracks[3].path = GA_PATH_POINTER; /* not a node path */
    ga_raw_clip raw;
    memset(&raw, 0, sizeof raw);
    raw.track_count = 5;
    raw.tracks = tracks;
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create_from_raw(rig, &raw, &options, &clip), GA_SUCCESS);
    assert_int_equal(diags->count, 4);
    assert_true(ts_has(diags, "RUNTIME_TRACK_INVALID"));
    assert_int_equal(ga_clip_track_count(clip), 1);
    assert_true(ga_clip_duration(clip) == 1.0f); /* raw.duration 0: the last key */
    assert_int_equal(ga_clip_targets(clip)[0].channel, 4);
    ga_pose pose;
    assert_int_equal(ga_pose_create(rig, NULL, &pose), GA_SUCCESS);
    ga_sample(clip, 0.5f, NULL, &pose);
    const uint32_t slot = (uint32_t)ga_rig_node_slot(rig, 1);
    assert_true(pose.scales[3 * slot] == 2.5f);
    ga_pose_destroy(NULL, &pose);
    ga_clip_free(clip);

    /* two tracks on one target: the later wins (reported) */
    tracks[0] = tracks[4];
    tracks[0].values = values + 3;
    tracks[0].channel = 7;
    raw.track_count = 1;
    ga_raw_track pair[2] = {tracks[0], tracks[4]};
    raw.tracks = pair;
    raw.track_count = 2;
    memset(diags, 0, sizeof *diags);
    assert_int_equal(ga_clip_create_from_raw(rig, &raw, &options, &clip), GA_SUCCESS);
    assert_true(ts_has(diags, "RUNTIME_CHANNEL_DUPLICATE_TARGET"));
    assert_int_equal(ga_clip_track_count(clip), 1);
    assert_int_equal(ga_clip_targets(clip)[0].channel, 4);
    ga_clip_free(clip);

    raw.tracks = NULL;
    assert_int_equal(ga_clip_create_from_raw(rig, &raw, NULL, &clip), GA_ERROR_INVALID_ARGUMENT);
    assert_null(clip);
    raw.track_count = 0; /* no tracks: a valid empty clip */
    assert_int_equal(ga_clip_create_from_raw(rig, &raw, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 0);
    assert_null(ga_clip_targets(clip));
    ga_clip_free(clip);
    assert_int_equal(ga_clip_create_from_raw(NULL, &raw, NULL, &clip), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_raw_clip_copy(NULL, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    free(diags);
    ga_rig_free(rig);
    ga_document_free(doc);
}

/* ---- targets --------------------------------------------------------------------------------------- */

static void test_targets_match_channels(void** state) {
    (void)state;
    ga_document* doc = mixed_document();
    ga_rig* rig = NULL;
    ga_clip* clip = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_int_equal(ga_clip_create(doc, rig, 0, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_target_count(clip), 5);
    assert_int_equal(ga_clip_target_count(clip), ga_clip_track_count(clip));
    const ga_clip_target* targets = ga_clip_targets(clip);
    assert_non_null(targets);
    const ga_animation* animation = &doc->animations[0];
    for (uint32_t i = 0; i < 5; i++) {
        const ga_clip_target* target = &targets[i];
        assert_int_equal(target->channel, i); /* channel order */
        const ga_animation_channel* channel = &animation->channels[target->channel];
        /* channel 4: the pointer /nodes/0/translation */
        const ga_path path = i == 4 ? GA_PATH_TRANSLATION : channel->path;
        const int32_t slot = ga_rig_node_slot(rig, i == 4 ? 0u : (uint32_t)channel->node);
        assert_int_equal(target->slot, slot);
        assert_int_equal(target->bank, (uint32_t)path); /* the node banks follow the path numbering */
        switch (path) {
        case GA_PATH_TRANSLATION:
        case GA_PATH_SCALE:
            assert_int_equal(target->width, 3);
            assert_int_equal(target->offset, 3 * (uint32_t)slot);
            assert_int_equal(target->kind, GA_VALUE_VECTOR);
            break;
        case GA_PATH_ROTATION:
            assert_int_equal(target->width, 4);
            assert_int_equal(target->offset, 4 * (uint32_t)slot);
            assert_int_equal(target->kind, GA_VALUE_QUATERNION);
            break;
        default:
            assert_int_equal(target->bank, GA_BANK_WEIGHTS);
            assert_int_equal(target->width, ga_rig_weights_count(rig, (uint32_t)slot));
            assert_int_equal(target->offset, ga_rig_weights_offset(rig, (uint32_t)slot));
            assert_int_equal(target->kind, GA_VALUE_VECTOR);
            break;
        }
        assert_true(target->offset + target->width <= ga_rig_bank_floats(rig, (ga_bank)target->bank));
    }
    assert_int_equal(ga_clip_target_count(NULL), 0);
    assert_null(ga_clip_targets(NULL));
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
}

/* ---- limits ---------------------------------------------------------------------------------------- */

/* The defect file: accessors without a bufferView (all zeros, valid) and a count of 2^28. */
static ga_document* huge_zero_document(void) {
    const char* json =
        "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{},{}],\"skins\":[{\"joints\":[1],"
        "\"inverseBindMatrices\":2}],"
        "\"accessors\":[{\"componentType\":5126,\"count\":268435456,\"type\":\"SCALAR\",\"min\":[0],\"max\":[0]},"
        "{\"componentType\":5126,\"count\":268435456,\"type\":\"VEC3\"},"
        "{\"componentType\":5126,\"count\":268435456,\"type\":\"MAT4\"}],"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}]}]}";
    ga_document* doc = NULL;
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    const ga_result result = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    if (result != GA_SUCCESS) ts_print(diags);
    free(diags);
    assert_int_equal(result, GA_SUCCESS);
    assert_true(strlen(json) < 600);
    return doc;
}

static void test_limits_refuse_huge_accessors_before_allocating(void** state) {
    (void)state;
    ga_document* doc = huge_zero_document();
    ts_diags* diags = calloc(1, sizeof *diags);
    recording rec = {0, 0};
    ga_runtime_options options = recording_options(&rec, diags);

    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, &options, &rig), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(rig);
    assert_true(ts_has_at(diags, "LIMIT_MEMORY", "/accessors/2"));
    assert_true(rec.largest < ((size_t)16 << 20));
    assert_int_equal(rec.live, 0);

    ga_raw_clip* raw = NULL;
    memset(diags, 0, sizeof *diags);
    assert_int_equal(ga_raw_clip_create(doc, 0, &options, &raw), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(raw);
    assert_true(ts_has_at(diags, "LIMIT_MEMORY", "/accessors/0"));
    assert_true(rec.largest < ((size_t)16 << 20));
    assert_int_equal(rec.live, 0);

    /* a rig without the skin's huge IBMs, then the clip: refused the same way */
    ga_runtime_options rig_options = options;
    rig_options.max_bytes = (uint64_t)32 << 30; /* explicit: allowed (but the allocator refuses 64 MiB+) */
    assert_int_equal(ga_rig_create(doc, &rig_options, &rig), GA_ERROR_OUT_OF_MEMORY);
    ga_document_free(doc);

    const char* json =
        "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}],"
        "\"accessors\":[{\"componentType\":5126,\"count\":268435456,\"type\":\"SCALAR\",\"min\":[0],\"max\":[0]},"
        "{\"componentType\":5126,\"count\":268435456,\"type\":\"VEC3\"}],"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]}";
    ga_load_options load;
    memset(&load, 0, sizeof load);
    load.skip_validation = 1;
    assert_int_equal(ga_load_memory(&load, json, strlen(json), NULL, &doc), GA_SUCCESS);
    assert_int_equal(ga_rig_create(doc, &options, &rig), GA_SUCCESS);
    ga_clip* clip = NULL;
    memset(diags, 0, sizeof *diags);
    rec.largest = 0;
    assert_int_equal(ga_clip_create(doc, rig, 0, &options, &clip), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(clip);
    assert_true(ts_has_at(diags, "LIMIT_MEMORY", "/accessors/0"));
    assert_true(rec.largest < ((size_t)16 << 20));

    /* a higher ratio does not make 1 GiB of keys from 400 bytes acceptable; a small explicit bound
     * refuses even ordinary clips */
    options.max_memory_ratio = 1000;
    assert_int_equal(ga_clip_create(doc, rig, 0, &options, &clip), GA_ERROR_LIMIT_EXCEEDED);
    ga_rig_free(rig);
    ga_document_free(doc);
    assert_int_equal(rec.live, 0);

    doc = mixed_document();
    options.max_memory_ratio = 0;
    options.max_bytes = 16; /* smaller than the keys of the first channel */
    assert_int_equal(ga_raw_clip_create(doc, 0, &options, &raw), GA_ERROR_LIMIT_EXCEEDED);
    options.max_bytes = 0;
    assert_int_equal(ga_raw_clip_create(doc, 0, &options, &raw), GA_SUCCESS);
    assert_int_equal(ga_rig_create(doc, &options, &rig), GA_SUCCESS);
    ga_raw_clip* copy = NULL;
    options.max_bytes = 16; /* a copy is bounded the same way */
    assert_int_equal(ga_raw_clip_copy(raw, &options, &copy), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(copy);
    options.max_bytes = 64; /* from_raw: the clip block is larger */
    assert_int_equal(ga_clip_create_from_raw(rig, raw, &options, &clip), GA_ERROR_LIMIT_EXCEEDED);
    assert_true(ts_has(diags, "LIMIT_MEMORY"));
    ga_raw_clip_free(raw);
    ga_rig_free(rig);
    ga_document_free(doc);
    assert_int_equal(rec.live, 0);
    free(diags);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_raw_values_equal_accessor_values),
        cmocka_unit_test(test_clip_from_raw_samples_like_clip_create),
        cmocka_unit_test(test_corpus_round_trips),
        cmocka_unit_test(test_edited_raw_clip_changes_samples),
        cmocka_unit_test(test_caller_built_raw_clip),
        cmocka_unit_test(test_targets_match_channels),
        cmocka_unit_test(test_limits_refuse_huge_accessors_before_allocating),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
