/* The C side of the web viewer (web/index.html, web/viewer.js): one viewer state per page, built
 * with emcc together with the library sources (web/build.sh). The page hands files over with
 * gav_add_file, loads one with gav_load and then asks for JSON (report, document summary, dumps)
 * or for float arrays (world and joint matrices, accessor data, curves) that it reads straight out
 * of the wasm heap. Only the public API of include/gltfanim.h is used.
 *
 * Returned pointers stay valid until the next call of the same function (or gav_load / gav_clear).
 * The page is single-threaded, so the state is one static struct: this file is page glue, not part
 * of the library (which keeps no global state). */
#include "gltfanim.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __EMSCRIPTEN__
#    include <emscripten.h>
#    define GAV_EXPORT EMSCRIPTEN_KEEPALIVE
#else
#    define GAV_EXPORT
#    include <time.h>
#endif

/* ---- growable text --------------------------------------------------------------------------- */

typedef struct gav_text {
    char* data;
    size_t length, capacity;
    int failed; /* out of memory: the text is cut, gav_text_get returns "" */
} gav_text;

static void gav_text_reserve(gav_text* text, size_t extra) {
    if (text->failed || text->length + extra + 1 <= text->capacity) return;
    size_t capacity = text->capacity ? text->capacity : 256;
    while (capacity < text->length + extra + 1) capacity *= 2;
    char* data = realloc(text->data, capacity);
    if (!data) {
        text->failed = 1;
        return;
    }
    text->data = data;
    text->capacity = capacity;
}

static void gav_text_printf(gav_text* text, const char* format, ...) {
    va_list args;
    va_start(args, format);
    char small[128];
    int n = vsnprintf(small, sizeof small, format, args);
    va_end(args);
    if (n < 0) return;
    gav_text_reserve(text, (size_t)n);
    if (text->failed) return;
    if ((size_t)n < sizeof small) memcpy(text->data + text->length, small, (size_t)n + 1);
    else {
        va_start(args, format);
        vsnprintf(text->data + text->length, (size_t)n + 1, format, args);
        va_end(args);
    }
    text->length += (size_t)n;
}

static void gav_text_clear(gav_text* text) {
    text->length = 0;
    text->failed = 0;
    if (text->data) text->data[0] = 0;
}

static const char* gav_text_get(gav_text* text) { return text->data && !text->failed ? text->data : ""; }

/* A JSON string literal; control characters escaped, other bytes as they are (UTF-8 stays UTF-8). */
static void gav_text_string(gav_text* text, const char* s, size_t length) {
    gav_text_printf(text, "\"");
    for (size_t i = 0; i < length; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\') gav_text_printf(text, "\\%c", c);
        else if (c < 0x20) gav_text_printf(text, "\\u%04x", c);
        else {
            gav_text_reserve(text, 1);
            if (text->failed) return;
            text->data[text->length++] = (char)c;
            text->data[text->length] = 0;
        }
    }
    gav_text_printf(text, "\"");
}

static void gav_text_cstring(gav_text* text, const char* s) {
    if (!s) gav_text_printf(text, "null");
    else gav_text_string(text, s, strlen(s));
}

/* %.9g as `gltfanim sample --format json` prints numbers (round-trips float32); null if not finite. */
static void gav_text_number(gav_text* text, double value) {
    if (isfinite(value)) gav_text_printf(text, "%.9g", value);
    else gav_text_printf(text, "null");
}

/* ---- allocation ------------------------------------------------------------------------------ */

/* The library wants 16-byte aligned blocks (ga_allocator); wasm32's malloc only guarantees 8. */
static void* gav_alloc(void* user, size_t size) {
    (void)user;
    size_t rounded = (size + 15u) & ~(size_t)15u;
    return aligned_alloc(16, rounded ? rounded : 16);
}

static void gav_free(void* user, void* ptr) {
    (void)user;
    free(ptr);
}

static const ga_allocator gav_allocator = {gav_alloc, gav_free, NULL};

/* ---- state ----------------------------------------------------------------------------------- */

typedef struct gav_file {
    char* name;
    uint8_t* data;
    size_t size;
} gav_file;

enum { GAV_MAX_FILES = 256 };

static struct gav_state {
    gav_file files[GAV_MAX_FILES];
    uint32_t file_count;

    ga_document* doc;
    ga_rig* rig;
    ga_clip** clips; /* one per animation, NULL where the clip could not be built */
    uint32_t clip_count;
    uint32_t node_count;

    ga_pose pose;         /* the sampled pose (ga_sample path) */
    const ga_pose* shown; /* the pose the matrices were computed from: &pose or the mixer's */
    uint32_t* cursor;     /* max track count entries */
    float* world;         /* 16 * node_count, slot order (ga_pose_world) */
    float* world_nodes;   /* 16 * node_count, glTF node order */
    double* world64;      /* 16 * node_count, slot order (ga_pose_world_f64) */
    float* joints;        /* 16 * max joint count */
    double* joints64;     /* 16 * max joint count */
    float* scratch;       /* accessor unpacking and curves */
    size_t scratch_floats;
    uint32_t scratch_count; /* floats written by the last accessor / curve call */

    ga_mixer* mixer;
    int32_t mixer_clips[2]; /* animation of action 0 and 1 */
    uint32_t mixer_from;    /* the action currently faded to (0 or 1) */

    gav_text report; /* load report */
    gav_text json;   /* every other JSON answer */
} gav;

static void gav_unload(void) {
    ga_mixer_free(gav.mixer);
    gav.mixer = NULL;
    for (uint32_t i = 0; i < gav.clip_count; i++) ga_clip_free(gav.clips[i]);
    free(gav.clips);
    gav.clips = NULL;
    gav.clip_count = 0;
    ga_pose_destroy(&gav_allocator, &gav.pose);
    gav.shown = NULL;
    free(gav.cursor);
    free(gav.world);
    free(gav.world_nodes);
    free(gav.world64);
    free(gav.joints);
    free(gav.joints64);
    gav.cursor = NULL;
    gav.world = gav.world_nodes = gav.joints = NULL;
    gav.world64 = gav.joints64 = NULL;
    ga_rig_free(gav.rig);
    gav.rig = NULL;
    ga_document_free(gav.doc);
    gav.doc = NULL;
    gav.node_count = 0;
}

/* Forgets the loaded document and every file handed over. */
GAV_EXPORT void gav_clear(void) {
    gav_unload();
    for (uint32_t i = 0; i < gav.file_count; i++) {
        free(gav.files[i].name);
        free(gav.files[i].data);
    }
    gav.file_count = 0;
}

/* Reserves `size` bytes for a file called `name` (the path the glTF's URIs use, e.g. "scene.bin")
 * and returns where the page copies its bytes; NULL when out of memory or files. A file of the same
 * name is replaced. */
GAV_EXPORT uint8_t* gav_add_file(const char* name, uint32_t size) {
    gav_unload(); /* documents reference file bytes: never change files under a loaded one */
    uint32_t index = gav.file_count;
    for (uint32_t i = 0; i < gav.file_count; i++)
        if (strcmp(gav.files[i].name, name) == 0) index = i;
    if (index == GAV_MAX_FILES) return NULL;
    uint8_t* data = malloc(size ? size : 1);
    char* copy = malloc(strlen(name) + 1);
    if (!data || !copy) {
        free(data);
        free(copy);
        return NULL;
    }
    strcpy(copy, name);
    if (index < gav.file_count) {
        free(gav.files[index].name);
        free(gav.files[index].data);
    } else gav.file_count++;
    gav.files[index] = (gav_file){copy, data, size};
    return data;
}

static const gav_file* gav_find_file(const char* name) {
    for (uint32_t i = 0; i < gav.file_count; i++)
        if (strcmp(gav.files[i].name, name) == 0) return &gav.files[i];
    /* A dropped folder keeps paths, a file dialog only base names: fall back to the base name. */
    const char* slash = strrchr(name, '/');
    if (slash) return gav_find_file(slash + 1);
    return NULL;
}

/* The load's external-file reader: the files the page handed over, by URI path. */
static ga_result gav_read_file(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                               uint64_t max_size, void** data, size_t* size) {
    (void)user;
    (void)base_dir;
    const gav_file* file = gav_find_file(uri_path);
    if (!file) return GA_ERROR_IO;
    size_t n = file->size < max_size ? file->size : (size_t)max_size;
    void* copy = alloc->alloc(alloc->user, n ? n : 1);
    if (!copy) return GA_ERROR_OUT_OF_MEMORY;
    if (n) memcpy(copy, file->data, n);
    *data = copy;
    *size = n;
    return GA_SUCCESS;
}

/* ---- load and report ------------------------------------------------------------------------- */

static const char* const gav_severity_names[] = {"error", "warning", "info", "hint"};

typedef struct gav_counts {
    uint32_t by_severity[4];
    uint32_t listed;
} gav_counts;

static void gav_collect(void* user, const ga_diagnostic* d) {
    gav_counts* counts = user;
    unsigned severity = (unsigned)d->severity < 4 ? (unsigned)d->severity : 3;
    counts->by_severity[severity]++;
    gav_text* t = &gav.report;
    gav_text_printf(t, "%s{\"code\":", counts->listed++ ? "," : "");
    gav_text_cstring(t, d->code);
    gav_text_printf(t, ",\"severity\":\"%s\",\"pointer\":", gav_severity_names[severity]);
    gav_text_cstring(t, d->pointer);
    gav_text_printf(t, ",\"offset\":%lld,\"message\":", (long long)d->offset);
    gav_text_cstring(t, d->message);
    gav_text_printf(t, ",\"blocks\":%d}", ga_diagnostic_blocks_loading(d));
}

static uint32_t gav_max_joints(void) {
    uint32_t most = 0;
    for (uint32_t s = 0; s < ga_rig_skin_count(gav.rig); s++)
        if (ga_rig_skin_joint_count(gav.rig, s) > most) most = ga_rig_skin_joint_count(gav.rig, s);
    return most;
}

static ga_result gav_build_runtime(ga_runtime_options* options) {
    ga_result r = ga_rig_create(gav.doc, options, &gav.rig);
    if (r != GA_SUCCESS) return r;
    gav.node_count = ga_rig_node_count(gav.rig);
    gav.clip_count = gav.doc->animation_count;
    gav.clips = calloc(gav.clip_count ? gav.clip_count : 1, sizeof *gav.clips);
    if (!gav.clips) return GA_ERROR_OUT_OF_MEMORY;
    uint32_t max_tracks = 1;
    for (uint32_t a = 0; a < gav.clip_count; a++) {
        if (ga_clip_create(gav.doc, gav.rig, a, options, &gav.clips[a]) != GA_SUCCESS) continue;
        if (ga_clip_track_count(gav.clips[a]) > max_tracks) max_tracks = ga_clip_track_count(gav.clips[a]);
    }
    size_t n = (size_t)gav.node_count * 16 + 16;
    size_t j = (size_t)gav_max_joints() * 16 + 16;
    gav.cursor = calloc(max_tracks, sizeof *gav.cursor);
    gav.world = calloc(n, sizeof(float));
    gav.world_nodes = calloc(n, sizeof(float));
    gav.world64 = calloc(n, sizeof(double));
    gav.joints = calloc(j, sizeof(float));
    gav.joints64 = calloc(j, sizeof(double));
    if (!gav.cursor || !gav.world || !gav.world_nodes || !gav.world64 || !gav.joints || !gav.joints64)
        return GA_ERROR_OUT_OF_MEMORY;
    return ga_pose_create(gav.rig, &gav_allocator, &gav.pose);
}

/* Loads the handed-over file `name` (.gltf or .glb) and builds the rig and one clip per animation.
 * Returns the ga_result; gav_report gives the diagnostics either way. */
GAV_EXPORT int gav_load(const char* name) {
    gav_unload();
    gav_text_clear(&gav.report);
    gav_text_printf(&gav.report, "{\"diagnostics\":[");
    gav_counts counts = {{0}, 0};
    const gav_file* file = gav_find_file(name);
    ga_result r = GA_ERROR_IO;
    if (file) {
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.allocator = gav_allocator;
        options.read_file = gav_read_file;
        options.diagnostic = gav_collect;
        options.diagnostic_user = &counts;
        r = ga_load_memory(&options, file->data, file->size, "", &gav.doc);
    }
    if (r == GA_SUCCESS) {
        ga_runtime_options runtime;
        memset(&runtime, 0, sizeof runtime);
        runtime.allocator = gav_allocator;
        runtime.diagnostic = gav_collect;
        runtime.diagnostic_user = &counts;
        r = gav_build_runtime(&runtime);
        if (r != GA_SUCCESS) gav_unload();
    }
    gav_text_printf(&gav.report, "],\"result\":");
    gav_text_cstring(&gav.report, ga_result_string(r));
    gav_text_printf(&gav.report, ",\"ok\":%d,\"errors\":%u,\"warnings\":%u,\"infos\":%u,\"hints\":%u}", r == GA_SUCCESS,
                    counts.by_severity[0], counts.by_severity[1], counts.by_severity[2], counts.by_severity[3]);
    if (r == GA_SUCCESS) {
        gav.shown = &gav.pose;
        ga_pose_world(gav.rig, &gav.pose, gav.world);
    }
    return (int)r;
}

/* The last load's report: {"diagnostics": [{code, severity, pointer, offset, message, blocks}],
 * "result", "ok", "errors", "warnings", "infos", "hints"}. */
GAV_EXPORT const char* gav_report(void) { return gav_text_get(&gav.report); }

static void gav_int_array(gav_text* t, const uint32_t* values, uint32_t count) {
    gav_text_printf(t, "[");
    for (uint32_t i = 0; i < count; i++) gav_text_printf(t, "%s%u", i ? "," : "", values[i]);
    gav_text_printf(t, "]");
}

static void gav_accessor_info(gav_text* t, int32_t accessor) {
    if (accessor < 0 || (uint32_t)accessor >= gav.doc->accessor_count) {
        gav_text_printf(t, "null");
        return;
    }
    const ga_accessor* a = &gav.doc->accessors[accessor];
    gav_text_printf(t, "{\"accessor\":%d,\"count\":%u,\"components\":%u}", accessor, a->count,
                    ga_accessor_components(a->type));
}

/* A summary of the loaded document for the page: nodes (name, parent, children, mesh, skin), scene
 * roots, animations (name, duration, channels with paths and pointers), skins, meshes with the
 * accessors of POSITION / JOINTS_0 / WEIGHTS_0 / indices. "null" when nothing is loaded. */
GAV_EXPORT const char* gav_info(void) {
    gav_text* t = &gav.json;
    gav_text_clear(t);
    const ga_document* d = gav.doc;
    if (!d) return "null";
    gav_text_printf(t, "{\"version\":\"%s\",\"kernel\":\"%s\",\"is_glb\":%d,\"generator\":", ga_version(),
                    ga_rig_kernel_path(gav.rig), d->is_glb);
    gav_text_string(t, d->asset.generator.data, d->asset.generator.length);
    gav_text_printf(t, ",\"scene\":%d,\"scenes\":[", d->scene);
    for (uint32_t s = 0; s < d->scene_count; s++) {
        gav_text_printf(t, "%s{\"name\":", s ? "," : "");
        gav_text_string(t, d->scenes[s].name.data, d->scenes[s].name.length);
        gav_text_printf(t, ",\"nodes\":");
        gav_int_array(t, d->scenes[s].nodes, d->scenes[s].node_count);
        gav_text_printf(t, "}");
    }
    gav_text_printf(t, "],\"nodes\":[");
    for (uint32_t n = 0; n < d->node_count; n++) {
        const ga_node* node = &d->nodes[n];
        gav_text_printf(t, "%s{\"name\":", n ? "," : "");
        gav_text_string(t, node->name.data, node->name.length);
        gav_text_printf(t, ",\"parent\":%d,\"mesh\":%d,\"skin\":%d,\"children\":", node->parent, node->mesh,
                        node->skin);
        gav_int_array(t, node->children, node->children_count);
        gav_text_printf(t, "}");
    }
    gav_text_printf(t, "],\"animations\":[");
    for (uint32_t a = 0; a < d->animation_count; a++) {
        const ga_animation* anim = &d->animations[a];
        gav_text_printf(t, "%s{\"name\":", a ? "," : "");
        gav_text_string(t, anim->name.data, anim->name.length);
        gav_text_printf(t, ",\"ok\":%d,\"duration\":", gav.clips[a] != NULL);
        gav_text_number(t, gav.clips[a] ? ga_clip_duration(gav.clips[a]) : 0.0);
        gav_text_printf(t, ",\"channels\":[");
        for (uint32_t c = 0; c < anim->channel_count; c++) {
            const ga_animation_channel* ch = &anim->channels[c];
            int has_sampler = ch->sampler >= 0 && (uint32_t)ch->sampler < anim->sampler_count;
            ga_interpolation interpolation =
                has_sampler ? anim->samplers[ch->sampler].interpolation : GA_INTERPOLATION_UNKNOWN;
            gav_text_printf(t, "%s{\"node\":%d,\"path\":\"%s\",\"interpolation\":\"%s\",\"input\":%d,\"pointer\":",
                            c ? "," : "", ch->node, ga_path_name(ch->path), ga_interpolation_name(interpolation),
                            has_sampler ? anim->samplers[ch->sampler].input : -1);
            gav_text_string(t, ch->pointer.data, ch->pointer.length);
            gav_text_printf(t, "}");
        }
        gav_text_printf(t, "]}");
    }
    gav_text_printf(t, "],\"skins\":[");
    for (uint32_t s = 0; s < d->skin_count; s++) {
        gav_text_printf(t, "%s{\"name\":", s ? "," : "");
        gav_text_string(t, d->skins[s].name.data, d->skins[s].name.length);
        gav_text_printf(t, ",\"joints\":");
        gav_int_array(t, d->skins[s].joints, d->skins[s].joint_count);
        gav_text_printf(t, "}");
    }
    gav_text_printf(t, "],\"meshes\":[");
    for (uint32_t m = 0; m < d->mesh_count; m++) {
        const ga_mesh* mesh = &d->meshes[m];
        gav_text_printf(t, "%s{\"name\":", m ? "," : "");
        gav_text_string(t, mesh->name.data, mesh->name.length);
        gav_text_printf(t, ",\"primitives\":[");
        for (uint32_t p = 0; p < mesh->primitive_count; p++) {
            const ga_primitive* prim = &mesh->primitives[p];
            gav_text_printf(t, "%s{\"mode\":%u,\"indices\":", p ? "," : "", prim->mode);
            gav_accessor_info(t, prim->indices);
            static const char* const wanted[] = {"POSITION", "JOINTS_0", "WEIGHTS_0"};
            for (int w = 0; w < 3; w++) {
                int32_t accessor = -1;
                for (uint32_t i = 0; i < prim->attribute_count; i++)
                    if (strcmp(prim->attributes[i].name.data, wanted[w]) == 0) accessor = prim->attributes[i].accessor;
                gav_text_printf(t, ",\"%s\":", wanted[w]);
                gav_accessor_info(t, accessor);
            }
            gav_text_printf(t, "}");
        }
        gav_text_printf(t, "]}");
    }
    gav_text_printf(t, "]}");
    return gav_text_get(t);
}

/* ---- sampling -------------------------------------------------------------------------------- */

static const ga_clip* gav_clip(int animation) {
    if (!gav.doc || animation < 0 || (uint32_t)animation >= gav.clip_count) return NULL;
    return gav.clips[animation];
}

/* Duration of animation `animation` (0 when it has no usable clip). */
GAV_EXPORT double gav_duration(int animation) {
    const ga_clip* clip = gav_clip(animation);
    return clip ? ga_clip_duration(clip) : 0.0;
}

static void gav_world_from(const ga_pose* pose) {
    gav.shown = pose;
    ga_pose_world(gav.rig, pose, gav.world);
    for (uint32_t slot = 0; slot < gav.node_count; slot++) {
        int32_t node = ga_rig_slot_node(gav.rig, slot);
        memcpy(gav.world_nodes + 16 * (size_t)node, gav.world + 16 * (size_t)slot, 16 * sizeof(float));
    }
}

/* Samples animation `animation` at `time` (seconds, rounded to float32 as the CLI does; -1 or an
 * unusable clip: the rest pose) and computes the world matrices. Returns 0 when nothing is loaded. */
GAV_EXPORT int gav_sample(int animation, double time) {
    if (!gav.doc) return 0;
    const ga_clip* clip = gav_clip(animation);
    if (clip) {
        memset(gav.cursor, 0, ga_clip_track_count(clip) * sizeof *gav.cursor);
        ga_sample(clip, (float)time, gav.cursor, &gav.pose);
    } else ga_pose_reset(gav.rig, &gav.pose);
    gav_world_from(&gav.pose);
    return 1;
}

GAV_EXPORT uint32_t gav_node_count(void) { return gav.node_count; }

/* World matrices of the last gav_sample / gav_mixer_update: 16 floats per node, glTF node order,
 * column-major (the runtime's float pass). */
GAV_EXPORT const float* gav_world(void) { return gav.world_nodes; }

/* Joint matrices of skin `skin` from the last world matrices: world(joint) * inverseBind, 16 floats
 * per joint (not premultiplied: skinned vertices come out in world space). NULL for a bad skin. */
GAV_EXPORT const float* gav_joints(int skin) {
    if (!gav.doc || skin < 0 || (uint32_t)skin >= ga_rig_skin_count(gav.rig)) return NULL;
    if (ga_skin_joint_matrices(gav.rig, (uint32_t)skin, gav.world, -1, gav.joints) != GA_SUCCESS) return NULL;
    return gav.joints;
}

/* The test contract (docs/WEB.md): samples `animation` at `time` and returns
 * {"node_count": n, "world": [16 n numbers, glTF node order]} (what == 0) or
 * {"skin_count": s, "joint_count": j, "joints": [16 j numbers: skin 0's joints, skin 1's, ...]}
 * (what == 1), with %.9g numbers. float32 == 0: the double reference pass, as `gltfanim sample`
 * prints by default; 1: the runtime's float pass (`--float32`, what the page draws). */
GAV_EXPORT const char* gav_dump(int animation, double time, int what, int float32) {
    gav_text* t = &gav.json;
    gav_text_clear(t);
    if (!gav_sample(animation, time)) return "null";
    if (!float32) ga_pose_world_f64(gav.rig, &gav.pose, gav.world64);
    if (what == 0) {
        gav_text_printf(t, "{\"node_count\":%u,\"world\":[", gav.node_count);
        for (uint32_t node = 0; node < gav.node_count; node++) {
            int32_t slot = ga_rig_node_slot(gav.rig, node);
            for (int i = 0; i < 16; i++) {
                size_t k = 16 * (size_t)slot + (size_t)i;
                gav_text_printf(t, "%s", (node | (uint32_t)i) ? "," : "");
                gav_text_number(t, float32 ? (double)gav.world[k] : gav.world64[k]);
            }
        }
        gav_text_printf(t, "]}");
        return gav_text_get(t);
    }
    uint32_t skins = ga_rig_skin_count(gav.rig), total = 0;
    for (uint32_t s = 0; s < skins; s++) total += ga_rig_skin_joint_count(gav.rig, s);
    gav_text_printf(t, "{\"skin_count\":%u,\"joint_count\":%u,\"joints\":[", skins, total);
    int first = 1;
    for (uint32_t s = 0; s < skins; s++) {
        uint32_t count = ga_rig_skin_joint_count(gav.rig, s);
        ga_result r = float32 ? ga_skin_joint_matrices(gav.rig, s, gav.world, -1, gav.joints)
                              : ga_skin_joint_matrices_f64(gav.rig, s, gav.world64, -1, gav.joints64);
        if (r != GA_SUCCESS) return "null";
        for (size_t k = 0; k < 16 * (size_t)count; k++) {
            gav_text_printf(t, "%s", first ? "" : ",");
            first = 0;
            gav_text_number(t, float32 ? (double)gav.joints[k] : gav.joints64[k]);
        }
    }
    gav_text_printf(t, "]}");
    return gav_text_get(t);
}

/* The KHR_animation_pointer channels of `animation` with the values of the shown pose:
 * [{"channel": c, "pointer": "...", "value": [..] or null}]. A value is null while the runtime does
 * not sample the channel (the clip has no property target for it). */
GAV_EXPORT const char* gav_pointers(int animation) {
    gav_text* t = &gav.json;
    gav_text_clear(t);
    if (!gav.doc || animation < 0 || (uint32_t)animation >= gav.doc->animation_count) return "[]";
    const ga_animation* anim = &gav.doc->animations[animation];
    const ga_clip* clip = gav.clips[animation];
    const ga_clip_target* targets = clip ? ga_clip_targets(clip) : NULL;
    uint32_t target_count = clip ? ga_clip_target_count(clip) : 0;
    int first = 1;
    gav_text_printf(t, "[");
    for (uint32_t c = 0; c < anim->channel_count; c++) {
        if (anim->channels[c].path != GA_PATH_POINTER) continue;
        gav_text_printf(t, "%s{\"channel\":%u,\"pointer\":", first ? "" : ",", c);
        first = 0;
        gav_text_string(t, anim->channels[c].pointer.data, anim->channels[c].pointer.length);
        gav_text_printf(t, ",\"value\":");
        /* node TRS and weights pointers drive the node banks, the others the property bank */
        const ga_clip_target* target = NULL;
        for (uint32_t i = 0; i < target_count; i++)
            if (targets[i].channel == c) target = &targets[i];
        const float* values = target && gav.shown ? ga_pose_bank(gav.shown, (ga_bank)target->bank) : NULL;
        if (!target || !values) gav_text_printf(t, "null");
        else {
            gav_text_printf(t, "[");
            for (uint32_t k = 0; k < target->width; k++) {
                gav_text_printf(t, "%s", k ? "," : "");
                gav_text_number(t, values[target->offset + k]);
            }
            gav_text_printf(t, "]");
        }
        gav_text_printf(t, "}");
    }
    gav_text_printf(t, "]");
    return gav_text_get(t);
}

/* ---- arrays: accessors and curves ------------------------------------------------------------ */

static float* gav_scratch(size_t floats) {
    if (floats > gav.scratch_floats) {
        float* data = realloc(gav.scratch, floats * sizeof(float));
        if (!data) return NULL;
        gav.scratch = data;
        gav.scratch_floats = floats;
    }
    return gav.scratch;
}

/* Floats written by the last gav_accessor / gav_curve. */
GAV_EXPORT uint32_t gav_array_count(void) { return gav.scratch_count; }

/* Every element of accessor `accessor` as floats (ga_accessor_unpack_floats: normalized integers
 * decoded, sparse applied); gav_array_count floats. NULL for a bad accessor. */
GAV_EXPORT const float* gav_accessor(int accessor) {
    gav.scratch_count = 0;
    if (!gav.doc || accessor < 0 || (uint32_t)accessor >= gav.doc->accessor_count) return NULL;
    size_t count = 0;
    if (ga_accessor_unpack_floats(gav.doc, (uint32_t)accessor, NULL, &count) != GA_SUCCESS) return NULL;
    float* out = gav_scratch(count ? count : 1);
    if (!out || ga_accessor_unpack_floats(gav.doc, (uint32_t)accessor, out, &count) != GA_SUCCESS) return NULL;
    gav.scratch_count = (uint32_t)count;
    return out;
}

/* The local translation (3), rotation (4) and scale (3) of `node` at `samples` times evenly spaced
 * over [from, to], sampled by the runtime (so STEP, LINEAR and CUBICSPLINE look as they play):
 * 10 floats per sample. Leaves the shown pose alone. NULL for bad arguments. */
GAV_EXPORT const float* gav_curve(int animation, int node, int samples, double from, double to) {
    gav.scratch_count = 0;
    const ga_clip* clip = gav_clip(animation);
    if (!clip || node < 0 || (uint32_t)node >= gav.node_count || samples < 2 || samples > 100000) return NULL;
    ga_pose pose;
    if (ga_pose_create(gav.rig, &gav_allocator, &pose) != GA_SUCCESS) return NULL;
    float* out = gav_scratch(10 * (size_t)samples);
    int32_t slot = ga_rig_node_slot(gav.rig, (uint32_t)node);
    if (out) {
        for (int i = 0; i < samples; i++) {
            double time = from + (to - from) * i / (samples - 1);
            ga_sample(clip, (float)time, NULL, &pose);
            float* o = out + 10 * (size_t)i;
            memcpy(o, pose.translations + 3 * slot, 3 * sizeof(float));
            memcpy(o + 3, pose.rotations + 4 * slot, 4 * sizeof(float));
            memcpy(o + 7, pose.scales + 3 * slot, 3 * sizeof(float));
        }
        gav.scratch_count = 10 * (uint32_t)samples;
    }
    ga_pose_destroy(&gav_allocator, &pose);
    return out;
}

/* ---- mixer: cross-fade between two clips ----------------------------------------------------- */

/* A new mixer with action 0 = animation `a` (playing, weight 1) and action 1 = animation `b`
 * (stopped). Returns 0 when either clip is unusable. */
GAV_EXPORT int gav_mixer_start(int a, int b) {
    ga_mixer_free(gav.mixer);
    gav.mixer = NULL;
    const ga_clip* clip_a = gav_clip(a);
    const ga_clip* clip_b = gav_clip(b);
    ga_mixer_options options;
    memset(&options, 0, sizeof options);
    options.allocator = gav_allocator;
    if (!clip_a || !clip_b || ga_mixer_create(gav.rig, &options, &gav.mixer) != GA_SUCCESS) return 0;
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = clip_a;
    int ok = ga_mixer_add_action(gav.mixer, &desc, NULL) == GA_SUCCESS;
    desc.clip = clip_b;
    ok = ok && ga_mixer_add_action(gav.mixer, &desc, NULL) == GA_SUCCESS;
    if (!ok) {
        ga_mixer_free(gav.mixer);
        gav.mixer = NULL;
        return 0;
    }
    gav.mixer_clips[0] = a;
    gav.mixer_clips[1] = b;
    gav.mixer_from = 0;
    ga_action_play(gav.mixer, 0);
    ga_mixer_update(gav.mixer, 0.0);
    gav_world_from(ga_mixer_pose(gav.mixer));
    return 1;
}

/* Cross-fades from the action shown now to the other one over `duration` seconds (three.js
 * crossFadeTo; `warp` also warps the time scales). The other action starts from its beginning. */
GAV_EXPORT void gav_mixer_cross_fade(double duration, int warp) {
    if (!gav.mixer) return;
    uint32_t from = gav.mixer_from, to = 1 - from;
    ga_action_reset(gav.mixer, to);
    ga_action_play(gav.mixer, to);
    ga_action_cross_fade(gav.mixer, from, to, duration, warp);
    gav.mixer_from = to;
}

/* Advances the mixer by `delta` seconds at `time_scale` and computes the world matrices of the
 * blended pose; both actions use `loop` (ga_loop_mode). A negative time scale plays the actions
 * backwards (their time scales -1) while the mixer's own time, which fades follow, keeps going
 * forwards (|time_scale|): a cross-fade also completes while playing backwards. */
GAV_EXPORT void gav_mixer_update(double delta, double time_scale, int loop) {
    if (!gav.mixer) return;
    ga_mixer_set_time_scale(gav.mixer, fabs(time_scale));
    for (uint32_t i = 0; i < 2; i++) {
        ga_action_set_time_scale(gav.mixer, i, time_scale < 0.0 ? -1.0 : 1.0);
        ga_action_set_loop(gav.mixer, i, (ga_loop_mode)loop, GA_REPEAT_FOREVER);
        ga_action_set_clamp_when_finished(gav.mixer, i, 1);
    }
    ga_mixer_update(gav.mixer, delta);
    gav_world_from(ga_mixer_pose(gav.mixer));
}

/* {"time": mixer time, "actions": [{"animation", "time", "weight", "running"}, x2]} or "null". */
GAV_EXPORT const char* gav_mixer_state(void) {
    gav_text* t = &gav.json;
    gav_text_clear(t);
    if (!gav.mixer) return "null";
    gav_text_printf(t, "{\"time\":");
    gav_text_number(t, ga_mixer_time(gav.mixer));
    gav_text_printf(t, ",\"actions\":[");
    for (uint32_t i = 0; i < 2; i++) {
        gav_text_printf(t, "%s{\"animation\":%d,\"time\":", i ? "," : "", gav.mixer_clips[i]);
        gav_text_number(t, ga_action_time(gav.mixer, i));
        gav_text_printf(t, ",\"weight\":");
        gav_text_number(t, ga_action_effective_weight(gav.mixer, i));
        gav_text_printf(t, ",\"running\":%d}", ga_action_is_running(gav.mixer, i));
    }
    gav_text_printf(t, "]}");
    return gav_text_get(t);
}

GAV_EXPORT void gav_mixer_stop(void) {
    ga_mixer_free(gav.mixer);
    gav.mixer = NULL;
    gav.shown = &gav.pose;
}

/* ---- bench ----------------------------------------------------------------------------------- */

static double gav_now_ms(void) {
#ifdef __EMSCRIPTEN__
    return emscripten_get_now();
#else
    return (double)clock() * 1e3 / CLOCKS_PER_SEC; /* a native build (warnings check) only */
#endif
}

/* Sequential playback (1/60 s steps, wrapping at the clip end, one cursor) of `animation`:
 * ga_sample + ga_pose_world for at least `min_ms` milliseconds (what == 0) or ga_sample alone
 * (what == 1). Returns nanoseconds per node per sample, -1 without a usable clip or a clock. Times come from
 * emscripten_get_now (performance.now: coarse in browsers, hence the long runs). */
GAV_EXPORT double gav_bench(int animation, double min_ms, int what) {
    const ga_clip* clip = gav_clip(animation);
    if (!clip || gav.node_count == 0) return -1.0;
    float duration = ga_clip_duration(clip);
    memset(gav.cursor, 0, ga_clip_track_count(clip) * sizeof *gav.cursor);
    double start = gav_now_ms(), elapsed = 0.0;
    double samples = 0.0;
    float time = 0.0f;
    /* The cap stops a run whose clock does not move (a browser's virtual time). */
    while (elapsed < min_ms && samples * gav.node_count < 3e8) {
        for (int i = 0; i < 256; i++) {
            ga_sample(clip, time, gav.cursor, &gav.pose);
            if (what == 0) ga_pose_world(gav.rig, &gav.pose, gav.world);
            time += 1.0f / 60.0f;
            if (time > duration) time = 0.0f;
        }
        samples += 256.0;
        elapsed = gav_now_ms() - start;
    }
    gav_world_from(&gav.pose);
    return elapsed > 0.0 ? elapsed * 1e6 / (samples * gav.node_count) : -1.0;
}
