/* gltfanim sample: evaluates animations at given times and prints local TRS, world matrices, morph
 * weights and skin joint matrices of every node (table, JSON or CSV). The JSON format is described
 * in docs/SAMPLE_FORMAT.md. */
#include "cli.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef enum output_format { FORMAT_TABLE, FORMAT_JSON, FORMAT_CSV } output_format;
typedef enum times_mode { TIMES_KEYS, TIMES_LIST, TIMES_FPS } times_mode;
enum { ANIMATION_ALL = -2, ANIMATION_NONE = -1 };

typedef struct sample_options {
    const char* path;
    const char* animation;   /* as given: N, NAME, all, none; NULL = all */
    long scene;              /* -1 = the document's default scene */
    times_mode times;
    const char* time_list;   /* --time / --times text */
    double fps;
    output_format format;
} sample_options;

/* Everything one run needs; buffers are sized for the whole document once. */
typedef struct sampler_state {
    const ga_document* doc;
    const ga_rig* rig;
    ga_pose pose;
    void* pose_memory;
    float* world;
    float* joints;
    int32_t scene;
    output_format format;
    int first_run;
} sampler_state;

typedef struct time_list {
    float* values;
    size_t count, capacity;
} time_list;

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static void print_help(void) {
    fputs("Usage: gltfanim sample FILE [--animation N|NAME|all|none] [--scene N]\n"
          "                       [--time T | --times T1,T2,... | --times keys | --fps F]\n"
          "                       [--format table|json|csv]\n"
          "\n"
          "Samples animations of a glTF 2.0 file and prints, for every node in glTF index order, the\n"
          "local translation, rotation (x, y, z, w; unit length), scale, the world matrix\n"
          "(column-major), the morph weights of nodes whose mesh has morph targets, and the joint\n"
          "matrices world(joint) * inverseBindMatrix of every skin (not premultiplied by the inverse\n"
          "world matrix of the skinned mesh node). Each animation is sampled alone over the rest pose.\n"
          "Interpolation follows glTF 2.0 Appendix C: times are clamped to [0, duration].\n"
          "\n"
          "Options:\n"
          "  --animation SEL   an animation index, an animation name, 'all' (default) or 'none'\n"
          "                    (the rest pose, sampled once at time 0)\n"
          "  --scene N         the scene reported in the output (default: the file's scene, else 0);\n"
          "                    every node is evaluated, nodes outside the scene along their glTF\n"
          "                    parent chain\n"
          "  --time T          one time in seconds\n"
          "  --times LIST      comma-separated times in seconds, or 'keys' (default): every distinct\n"
          "                    key time of the animation, the midpoint between successive keys, the\n"
          "                    last key + 0.25 s, and 0 when the first key is later than 0\n"
          "  --fps F           times 0, 1/F, 2/F, ... up to the animation's duration\n"
          "  --format FORMAT   table (default), json (docs/SAMPLE_FORMAT.md) or csv\n"
          "  -h, --help        show this help and exit\n"
          "\n"
          "Times are parsed as decimal numbers (double) and then rounded to float32, the precision\n"
          "of glTF key times: --time 0.1 samples at 0.100000001490116, which is exactly a key stored\n"
          "as 0.1 in the file. Times are printed as the float32 value with 9 significant digits.\n"
          "\n"
          "Exit status: 0 success, 1 the file could not be loaded or sampled, 2 usage error.\n", stdout);
}

static int usage_error(const char* message, const char* argument) {
    fprintf(stderr, "error: sample: %s", message);
    if (argument) fprintf(stderr, " '%s'", argument);
    fputs("\nRun 'gltfanim sample --help' for usage.\n", stderr);
    return CLI_USAGE;
}

static int parse_format(const char* text, output_format* format) {
    if (strcmp(text, "table") == 0) *format = FORMAT_TABLE;
    else if (strcmp(text, "json") == 0) *format = FORMAT_JSON;
    else if (strcmp(text, "csv") == 0) *format = FORMAT_CSV;
    else return usage_error("unknown format (expected table, json or csv):", text);
    return CLI_OK;
}

/* A non-negative decimal integer that fits in a long. */
static int parse_index(const char* text, long* out) {
    if (!text[0] || strspn(text, "0123456789") != strlen(text) || strlen(text) > 9) return 0;
    *out = strtol(text, NULL, 10);
    return 1;
}

static int list_times(const char* text, time_list* out);

/* 1 when `text` is a valid comma-separated list of decimal times. */
static int valid_time_list(const char* text) {
    time_list scratch = {NULL, 0, 0};
    int ok = list_times(text, &scratch);
    free(scratch.values);
    return ok;
}

static int set_times(sample_options* o, times_mode mode, const char* text, int* times_given) {
    if (*times_given) return usage_error("only one of --time, --times and --fps may be given", NULL);
    *times_given = 1;
    o->times = mode;
    o->time_list = text;
    if (mode == TIMES_FPS && (!cli_parse_double(text, &o->fps) || !(o->fps > 0.0)))
        return usage_error("--fps needs a positive number, got", text);
    if (mode == TIMES_LIST && strcmp(text, "keys") == 0) o->times = TIMES_KEYS;
    else if (mode == TIMES_LIST && !valid_time_list(text))
        return usage_error("times must be decimal numbers separated by commas, got", text);
    return CLI_OK;
}

/* Handles one option with a value (argv[*i] is the option). Returns CLI_OK, an exit code, or -1 when
 * the option is not one of ours. */
static int parse_valued_option(int argc, char** argv, int* i, sample_options* o, int* times_given) {
    static const char* const names[] = {"--animation", "--scene", "--time", "--times", "--fps", "--format"};
    const char* arg = argv[*i];
    for (size_t n = 0; n < sizeof names / sizeof names[0]; n++) {
        size_t length = strlen(names[n]);
        const char* value = NULL;
        if (strcmp(arg, names[n]) == 0) {
            if (*i + 1 >= argc) return usage_error("missing value after", arg);
            value = argv[++*i];
        } else if (strncmp(arg, names[n], length) == 0 && arg[length] == '=') {
            value = arg + length + 1;
        } else {
            continue;
        }
        switch (n) {
        case 0: o->animation = value; return CLI_OK;
        case 1: return parse_index(value, &o->scene) ? CLI_OK : usage_error("--scene needs an index, got", value);
        case 2: return set_times(o, TIMES_LIST, value, times_given);
        case 3: return set_times(o, TIMES_LIST, value, times_given);
        case 4: return set_times(o, TIMES_FPS, value, times_given);
        default: return parse_format(value, &o->format);
        }
    }
    return -1;
}

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_arguments(int argc, char** argv, sample_options* o) {
    int only_paths = 0, times_given = 0;
    for (int i = 1; i < argc; i++) {
        const char* arg = argv[i];
        int code = CLI_OK;
        if (only_paths || arg[0] != '-' || arg[1] == '\0') {
            if (o->path) return usage_error("unexpected argument", arg);
            o->path = arg;
        } else if (strcmp(arg, "--") == 0) {
            only_paths = 1;
        } else if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            print_help();
            return CLI_OK;
        } else {
            code = parse_valued_option(argc, argv, &i, o, &times_given);
            if (code == -1) code = usage_error("unknown option", arg);
        }
        if (code != CLI_OK) return code;
    }
    if (!o->path) return usage_error("missing FILE", NULL);
    return -1;
}

/* ================================================================================================
 * Times
 * ============================================================================================== */

static int times_push(time_list* list, float value) {
    if (list->count == list->capacity) {
        size_t capacity = list->capacity ? 2 * list->capacity : 64;
        float* values = (float*)realloc(list->values, capacity * sizeof(float));
        if (!values) return 0;
        list->values = values;
        list->capacity = capacity;
    }
    list->values[list->count++] = value;
    return 1;
}

static int compare_floats(const void* a, const void* b) {
    float x = *(const float*)a, y = *(const float*)b;
    return (x > y) - (x < y);
}

/* Sorts and removes duplicates. */
static void times_unique(time_list* list) {
    if (list->count == 0) return;
    qsort(list->values, list->count, sizeof(float), compare_floats);
    size_t kept = 1;
    for (size_t i = 1; i < list->count; i++)
        if (list->values[i] != list->values[kept - 1]) list->values[kept++] = list->values[i];
    list->count = kept;
}

/* Every key time of the raw clip's tracks (the channels the runtime plays). */
static int collect_key_times(const ga_raw_clip* raw, time_list* keys) {
    for (uint32_t t = 0; t < raw->track_count; t++)
        for (uint32_t k = 0; k < raw->tracks[t].key_count; k++)
            if (!times_push(keys, raw->tracks[t].times[k])) return 0;
    times_unique(keys);
    return 1;
}

/* --times keys: distinct keys, midpoints, last + 0.25 and 0 when the first key is later. */
static int key_times(const ga_raw_clip* raw, time_list* out) {
    time_list keys = {NULL, 0, 0};
    int ok = !raw || collect_key_times(raw, &keys);
    for (size_t i = 0; ok && i < keys.count; i++) {
        ok = times_push(out, keys.values[i]);
        if (ok && i + 1 < keys.count)
            ok = times_push(out, (float)(((double)keys.values[i] + (double)keys.values[i + 1]) / 2.0));
    }
    if (ok && keys.count > 0) ok = times_push(out, (float)((double)keys.values[keys.count - 1] + 0.25));
    if (ok && (keys.count == 0 || keys.values[0] > 0.0f)) ok = times_push(out, 0.0f);
    free(keys.values);
    if (ok) times_unique(out);
    return ok;
}

static int list_times(const char* text, time_list* out) {
    char number[64];
    for (const char* p = text;;) {
        size_t length = strcspn(p, ",");
        double value = 0.0;
        if (length == 0 || length >= sizeof number) return 0;
        memcpy(number, p, length);
        number[length] = '\0';
        if (!cli_parse_double(number, &value) || !times_push(out, (float)value)) return 0;
        if (p[length] == '\0') return 1;
        p += length + 1;
    }
}

static int fps_times(double fps, float duration, time_list* out) {
    for (uint64_t i = 0;; i++) {
        float t = (float)((double)i / fps);
        if (t > duration || i > 10000000u) return i > 0;
        if (!times_push(out, t)) return 0;
    }
}

/* ================================================================================================
 * Output
 * ============================================================================================== */

static void json_floats(FILE* out, const float* values, size_t count) {
    fputc('[', out);
    for (size_t i = 0; i < count; i++) {
        if (i) fputc(',', out);
        cli_json_float(out, values[i]);
    }
    fputc(']', out);
}

static void json_name(FILE* out, ga_string name) {
    if (name.data && name.length) cli_json_string(out, name.data, name.length);
    else fputs("null", out);
}

static void json_node(const sampler_state* s, uint32_t node) {
    const ga_node* n = &s->doc->nodes[node];
    uint32_t slot = (uint32_t)ga_rig_node_slot(s->rig, node);
    fprintf(stdout, "{\"node\":%u,\"name\":", node);
    json_name(stdout, n->name);
    fprintf(stdout, ",\"parent\":%d,\"translation\":", (int)n->parent);
    json_floats(stdout, s->pose.translations + 3 * (size_t)slot, 3);
    fputs(",\"rotation\":", stdout);
    json_floats(stdout, s->pose.rotations + 4 * (size_t)slot, 4);
    fputs(",\"scale\":", stdout);
    json_floats(stdout, s->pose.scales + 3 * (size_t)slot, 3);
    fputs(",\"world\":", stdout);
    json_floats(stdout, s->world + 16 * (size_t)slot, 16);
    uint32_t weights = ga_rig_weights_count(s->rig, slot);
    if (weights) {
        fputs(",\"weights\":", stdout);
        json_floats(stdout, s->pose.weights + ga_rig_weights_offset(s->rig, slot), weights);
    }
    fputc('}', stdout);
}

static void json_skin(const sampler_state* s, uint32_t skin) {
    const ga_skin* k = &s->doc->skins[skin];
    fprintf(stdout, "{\"skin\":%u,\"joints\":[", skin);
    for (uint32_t j = 0; j < k->joint_count; j++) fprintf(stdout, j ? ",%u" : "%u", k->joints[j]);
    fputs("],\"joint_matrices\":[", stdout);
    for (uint32_t j = 0; j < k->joint_count; j++) {
        if (j) fputc(',', stdout);
        json_floats(stdout, s->joints + 16 * (size_t)j, 16);
    }
    fputs("]}", stdout);
}

static void json_sample(const sampler_state* s, float time, int first) {
    fputs(first ? "{\"time\":" : ",{\"time\":", stdout);
    cli_json_float(stdout, time);
    fputs(",\"nodes\":[", stdout);
    for (uint32_t node = 0; node < s->doc->node_count; node++) {
        if (node) fputc(',', stdout);
        json_node(s, node);
    }
    fputs("],\"skins\":[", stdout);
    for (uint32_t skin = 0; skin < s->doc->skin_count; skin++) {
        if (skin) fputc(',', stdout);
        if (ga_skin_joint_matrices(s->rig, skin, s->world, -1, s->joints) == GA_SUCCESS) json_skin(s, skin);
    }
    fputs("]}", stdout);
}

static void text_floats(const float* values, size_t count, const char* separator) {
    for (size_t i = 0; i < count; i++) fprintf(stdout, "%s%.9g", i ? separator : "", (double)values[i]);
}

static void csv_name(ga_string name) {
    fputc('"', stdout);
    for (size_t i = 0; i < name.length; i++) {
        if (name.data[i] == '"') fputc('"', stdout);
        fputc(name.data[i], stdout);
    }
    fputc('"', stdout);
}

static void csv_sample(const sampler_state* s, int animation, float time) {
    for (uint32_t node = 0; node < s->doc->node_count; node++) {
        uint32_t slot = (uint32_t)ga_rig_node_slot(s->rig, node);
        fprintf(stdout, "%d,%.9g,%u,", animation, (double)time, node);
        csv_name(s->doc->nodes[node].name);
        fprintf(stdout, ",%d,", (int)s->doc->nodes[node].parent);
        text_floats(s->pose.translations + 3 * (size_t)slot, 3, ",");
        fputc(',', stdout);
        text_floats(s->pose.rotations + 4 * (size_t)slot, 4, ",");
        fputc(',', stdout);
        text_floats(s->pose.scales + 3 * (size_t)slot, 3, ",");
        fputc(',', stdout);
        text_floats(s->world + 16 * (size_t)slot, 16, ",");
        fputc(',', stdout);
        text_floats(s->pose.weights + ga_rig_weights_offset(s->rig, slot), ga_rig_weights_count(s->rig, slot), " ");
        fputc('\n', stdout);
    }
}

static void table_sample(const sampler_state* s, float time) {
    fprintf(stdout, "  t = %.9g s\n", (double)time);
    fprintf(stdout, "    %5s  %-24s  %-32s  %-44s  %s\n", "node", "name", "translation", "rotation (x y z w)", "scale");
    for (uint32_t node = 0; node < s->doc->node_count; node++) {
        uint32_t slot = (uint32_t)ga_rig_node_slot(s->rig, node);
        const ga_string name = s->doc->nodes[node].name;
        fprintf(stdout, "    %5u  %-24.24s  ", node, name.length ? name.data : "-");
        const float* t = s->pose.translations + 3 * (size_t)slot;
        const float* r = s->pose.rotations + 4 * (size_t)slot;
        const float* sc = s->pose.scales + 3 * (size_t)slot;
        fprintf(stdout, "%10.5g %10.5g %10.5g  %10.5g %10.5g %10.5g %10.5g  %10.5g %10.5g %10.5g",
                (double)t[0], (double)t[1], (double)t[2], (double)r[0], (double)r[1], (double)r[2], (double)r[3],
                (double)sc[0], (double)sc[1], (double)sc[2]);
        uint32_t weights = ga_rig_weights_count(s->rig, slot);
        if (weights) {
            fputs("  weights ", stdout);
            text_floats(s->pose.weights + ga_rig_weights_offset(s->rig, slot), weights, " ");
        }
        fputc('\n', stdout);
    }
}

static void begin_output(const sampler_state* s, const char* path) {
    if (s->format == FORMAT_JSON) {
        fprintf(stdout, "{\"generator\":\"gltfanim %s\",\"file\":", ga_version());
        cli_json_string(stdout, path, strlen(path));
        fprintf(stdout, ",\"scene\":%d,\"runs\":[", (int)s->scene);
    } else if (s->format == FORMAT_CSV) {
        fputs("animation,time,node,name,parent,tx,ty,tz,rx,ry,rz,rw,sx,sy,sz", stdout);
        for (int i = 0; i < 16; i++) fprintf(stdout, ",m%d", i);
        fputs(",weights\n", stdout);
    }
}

static void end_output(const sampler_state* s) {
    if (s->format == FORMAT_JSON) fputs("]}\n", stdout);
}

static void begin_run(sampler_state* s, int animation, float duration) {
    if (s->format == FORMAT_CSV) return;
    ga_string name = {NULL, 0};
    if (animation >= 0) name = s->doc->animations[animation].name;
    if (s->format == FORMAT_TABLE) {
        if (animation >= 0)
            fprintf(stdout, "%sanimation %d %s (duration %.9g s)\n", s->first_run ? "" : "\n", animation,
                    name.length ? name.data : "-", (double)duration);
        else
            fprintf(stdout, "%srest pose\n", s->first_run ? "" : "\n");
    } else {
        fputs(s->first_run ? "{\"animation\":" : ",{\"animation\":", stdout);
        if (animation >= 0) fprintf(stdout, "%d", animation);
        else fputs("-1", stdout);
        fputs(",\"name\":", stdout);
        json_name(stdout, name);
        fputs(",\"duration\":", stdout);
        cli_json_float(stdout, duration);
        fputs(",\"samples\":[", stdout);
    }
    s->first_run = 0;
}

static void end_run(const sampler_state* s) {
    if (s->format == FORMAT_JSON) fputs("]}", stdout);
}

/* ================================================================================================
 * Sampling
 * ============================================================================================== */

/* `raw` is the animation's raw clip, NULL for the rest pose. */
static int run_times(const sample_options* o, const ga_raw_clip* raw, float duration, time_list* out) {
    if (!raw && o->times != TIMES_LIST) return times_push(out, 0.0f); /* rest pose: one sample */
    switch (o->times) {
    case TIMES_LIST: return list_times(o->time_list, out);
    case TIMES_FPS: return fps_times(o->fps, duration, out);
    default: return key_times(raw, out);
    }
}

static void emit_sample(sampler_state* s, int animation, float time, int first) {
    ga_pose_world(s->rig, &s->pose, s->world);
    if (s->format == FORMAT_JSON) json_sample(s, time, first);
    else if (s->format == FORMAT_CSV) csv_sample(s, animation, time);
    else table_sample(s, time);
}

/* One animation (or the rest pose when animation < 0) at every requested time. */
static int sample_run(sampler_state* s, const sample_options* o, int animation) {
    ga_raw_clip* raw = NULL;
    ga_clip* clip = NULL;
    if (animation >= 0) { /* the decoded keys (bounded by the runtime's memory limit), then the clip */
        ga_result result = ga_raw_clip_create(s->doc, (uint32_t)animation, NULL, &raw);
        if (result == GA_SUCCESS) result = ga_clip_create_from_raw(s->rig, raw, NULL, &clip);
        if (result != GA_SUCCESS) {
            fprintf(stderr, "error: sample: cannot build animation %d: %s\n", animation, ga_result_string(result));
            ga_raw_clip_free(raw);
            return CLI_INVALID_INPUT;
        }
    }
    uint32_t* cursor = clip ? (uint32_t*)calloc(ga_clip_track_count(clip) + 1u, sizeof(uint32_t)) : NULL;
    time_list times = {NULL, 0, 0};
    float duration = clip ? ga_clip_duration(clip) : 0.0f;
    int code = (!clip || cursor) && run_times(o, raw, duration, &times) ? CLI_OK : CLI_INVALID_INPUT;
    ga_raw_clip_free(raw);
    if (code == CLI_OK) {
        begin_run(s, animation, duration);
        for (size_t i = 0; i < times.count; i++) {
            if (clip) ga_sample(clip, times.values[i], cursor, &s->pose);
            else ga_pose_reset(s->rig, &s->pose);
            emit_sample(s, animation, times.values[i], i == 0);
        }
        end_run(s);
    } else {
        fputs("error: sample: out of memory\n", stderr);
    }
    free(times.values);
    free(cursor);
    ga_clip_free(clip);
    return code;
}

/* The animations to run: all, none (-1), an index or a name. */
static int select_animation(const ga_document* doc, const char* text, int* out) {
    long index = 0;
    if (!text || strcmp(text, "all") == 0) *out = ANIMATION_ALL;
    else if (strcmp(text, "none") == 0) *out = ANIMATION_NONE;
    else if (parse_index(text, &index) && index < (long)doc->animation_count) *out = (int)index;
    else {
        for (uint32_t a = 0; a < doc->animation_count; a++) {
            ga_string name = doc->animations[a].name;
            if (name.data && strlen(text) == name.length && memcmp(name.data, text, name.length) == 0) {
                *out = (int)a;
                return CLI_OK;
            }
        }
        return usage_error("no such animation (index or name):", text);
    }
    return CLI_OK;
}

static int sample_all(sampler_state* s, const sample_options* o, int selection) {
    if (selection != ANIMATION_ALL || s->doc->animation_count == 0)
        return sample_run(s, o, selection == ANIMATION_ALL ? ANIMATION_NONE : selection);
    for (uint32_t a = 0; a < s->doc->animation_count; a++) {
        int code = sample_run(s, o, (int)a);
        if (code != CLI_OK) return code;
    }
    return CLI_OK;
}

static int choose_scene(const ga_document* doc, long requested, int32_t* out) {
    if (requested >= 0) {
        if (requested >= (long)doc->scene_count) return usage_error("no such scene", NULL);
        *out = (int32_t)requested;
    } else {
        *out = doc->scene >= 0 ? doc->scene : (doc->scene_count > 0 ? 0 : -1);
    }
    return CLI_OK;
}

static int allocate_state(sampler_state* s) {
    size_t nodes = ga_rig_node_count(s->rig), joints = 1;
    for (uint32_t k = 0; k < ga_rig_skin_count(s->rig); k++)
        if (ga_rig_skin_joint_count(s->rig, k) > joints) joints = ga_rig_skin_joint_count(s->rig, k);
    size_t bytes = ga_pose_bytes(s->rig);
    s->pose_memory = aligned_alloc(16, bytes ? bytes : 16);
    s->world = (float*)malloc(16 * sizeof(float) * (nodes ? nodes : 1));
    s->joints = (float*)malloc(16 * sizeof(float) * joints);
    if (!s->pose_memory || !s->world || !s->joints) return 0;
    return ga_pose_init(s->rig, s->pose_memory, bytes, &s->pose) == GA_SUCCESS;
}

static int run(const sample_options* o, const ga_document* doc) {
    sampler_state s;
    memset(&s, 0, sizeof s);
    s.doc = doc;
    s.format = o->format;
    s.first_run = 1;
    int selection = ANIMATION_ALL;
    int code = select_animation(doc, o->animation, &selection);
    if (code == CLI_OK) code = choose_scene(doc, o->scene, &s.scene);
    if (code != CLI_OK) return code;
    ga_rig* rig = NULL;
    if (ga_rig_create(doc, NULL, &rig) != GA_SUCCESS) {
        fputs("error: sample: cannot build the node hierarchy\n", stderr);
        return CLI_INVALID_INPUT;
    }
    s.rig = rig;
    if (allocate_state(&s)) {
        begin_output(&s, o->path);
        code = sample_all(&s, o, selection);
        end_output(&s);
    } else {
        fputs("error: sample: out of memory\n", stderr);
        code = CLI_INVALID_INPUT;
    }
    free(s.pose_memory);
    free(s.world);
    free(s.joints);
    ga_rig_free(rig);
    return code;
}

int cli_sample(int argc, char** argv) {
    sample_options o;
    memset(&o, 0, sizeof o);
    o.scene = -1;
    int code = parse_arguments(argc, argv, &o);
    if (code >= 0) return code;
    ga_document* doc = NULL;
    code = cli_load(o.path, NULL, 0, &doc);
    if (code == CLI_OK) code = run(&o, doc);
    ga_document_free(doc);
    return code;
}
