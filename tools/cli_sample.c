/* gltfanim sample: evaluates animations at given times and prints local TRS, world matrices, morph
 * weights and skin joint matrices of every node, and the KHR_animation_pointer properties the
 * animation targets (table, JSON or CSV). The JSON format is described
 * in docs/SAMPLE_FORMAT.md. The local values printed are the runtime's (ga_sample). By default world
 * and joint matrices come from the double pass: the locals interpolated again in double from the keys
 * (ga_sample_raw_f64) and composed in double (ga_pose_f64_world), as a spec reference does; --float32
 * prints the runtime's float world pass instead (ga_pose_world, ga_skin_joint_matrices).
 *
 * The work is bounded before it starts: the keys the selected animations decode (--max-keys) and the
 * node samples (times x nodes, --max-samples) are counted first, and a run over a limit is refused
 * (exit 1, LIMIT_EXCEEDED) with an error naming the option, so nothing is silently cut short. */
#include "cli.h"

#include <float.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const char verb[] = "sample";

typedef enum output_format { FORMAT_TABLE, FORMAT_JSON, FORMAT_CSV } output_format;
typedef enum times_mode { TIMES_KEYS, TIMES_LIST, TIMES_FPS } times_mode;
enum { ANIMATION_ALL = -2, ANIMATION_NONE = -1 };

#define DEFAULT_MAX_SAMPLES 10000000ull /* node samples: sample times x nodes, summed over the runs */
#define DEFAULT_MAX_KEYS 10000000ull    /* keys over the channels of the selected animations */
#define MAX_FPS 1e9

typedef struct sample_options {
    const char* path;
    const char* animation; /* as given: N, NAME, all, none; NULL = all */
    long long scene;       /* -1 = the document's default scene */
    times_mode times;
    const char* time_list; /* --time / --times text */
    double fps;
    output_format format;
    unsigned long long max_samples;
    unsigned long long max_keys;
    int float32; /* world and joint matrices from the float pass */
    int quiet;
    const char* output; /* -o FILE */
} sample_options;

typedef struct time_list {
    float* values;
    size_t count, capacity;
} time_list;

/* One run: an animation (or the rest pose) and its times, planned before any output. */
typedef struct run_plan {
    int animation;    /* -1: rest pose */
    ga_raw_clip* raw; /* the decoded keys: the double-precision pass samples them (ga_sample_raw_f64) */
    ga_clip* clip;
    float duration;
    time_list times;
    uint32_t* properties; /* rig properties the animation's pointer channels target, in order of first
                             appearance among its channels */
    size_t property_count;
} run_plan;

/* Everything the output needs; buffers are sized for the whole document once. */
typedef struct sampler_state {
    const ga_document* doc;
    const ga_rig* rig;
    ga_pose pose;
    void* pose_memory;
    ga_pose_f64 pose64; /* the double pass's locals (not with --float32) */
    float* world32;
    double* world; /* what is printed: the double pass, or world32 widened (--float32) */
    float* joints32;
    double* joints;        /* per skin, 16 * joint_count */
    float* property_value; /* the widest rig property */
    const run_plan* run;   /* the run being printed */
    uint32_t* cursor;      /* the run's clip cursor */
    int32_t scene;
    output_format format;
    int float32;
    int first_run;
} sampler_state;

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static void print_help(void) {
    fputs("Usage: gltfanim sample FILE [-a N|NAME|all|none] [--scene N]\n"
          "                       [-t T | --times T1,T2,... | --times keys | --fps F]\n"
          "                       [-f table|json|csv] [--float32] [-o OUT] [-q]\n"
          "                       [--max-samples N] [--max-keys N]\n"
          "\n"
          "Samples animations of a glTF 2.0 file and prints, for every node in glTF index order, the\n"
          "local translation, rotation (x, y, z, w; unit length), scale, the world matrix\n"
          "(column-major), the morph weights of nodes whose mesh has morph targets, and the joint\n"
          "matrices world(joint) * inverseBindMatrix of every skin (not premultiplied by the inverse\n"
          "world matrix of the skinned mesh node); then the value of every KHR_animation_pointer\n"
          "property the animation targets (one entry per pointer, values as a list of numbers).\n"
          "Each animation is sampled alone over the rest pose.\n"
          "Interpolation follows glTF 2.0 Appendix C: times are clamped to [0, duration]. Local\n"
          "values are the runtime's (float32); world and joint matrices are composed in double\n"
          "precision from the local values interpolated in double (see docs/SAMPLE_FORMAT.md,\n"
          "\"Precision\").\n"
          "\n"
          "Options:\n"
          "  -a, --animation SEL  an animation index, an animation name, 'all' (default) or 'none'\n"
          "                       (the rest pose, sampled once at time 0)\n"
          "  --scene N            the scene reported in the output (default: the file's scene, else 0);\n"
          "                       every node is evaluated, nodes outside the scene along their glTF\n"
          "                       parent chain\n"
          "  -t, --time T         one time in seconds\n"
          "  --times LIST         comma-separated times in seconds, or 'keys' (default): every distinct\n"
          "                       key time of the animation, the midpoint between successive keys, the\n"
          "                       last key + 0.25 s, and 0 when the first key is later than 0\n"
          "  --fps F              times 0, 1/F, 2/F, ... up to the animation's duration (0 < F <= 1e9)\n"
          "  -f, --format FORMAT  table (default: aligned columns, 6 significant digits, with world and\n"
          "                       joint matrices), json (docs/SAMPLE_FORMAT.md) or csv\n"
          "  --float32            world and joint matrices from the runtime's float32 pass (what\n"
          "                       ga_pose_world / ga_skin_joint_matrices return) instead of double\n"
          "  -o, --output OUT     write the output to OUT (replaced atomically, only on success)\n"
          "  -q, --quiet          no notes on stderr (errors are still printed)\n"
          "  --max-samples N      refuse runs of more than N node samples (sample times x nodes,\n"
          "                       summed over the runs; default 10000000)\n"
          "  --max-keys N         refuse animations with more than N keys in all over their channels\n"
          "                       (default 10000000)\n"
          "  -h, --help           show this help and exit\n"
          "\n"
          "Times are parsed as decimal numbers (double) and then rounded to float32, the precision\n"
          "of glTF key times: --time 0.1 samples at 0.100000001490116, which is exactly a key stored\n"
          "as 0.1 in the file. Times are printed as the float32 value with 9 significant digits.\n"
          "\n"
          "Exit status: 0 success, 1 the file could not be loaded or sampled (also a run over\n"
          "--max-samples or --max-keys: LIMIT_EXCEEDED), 2 usage error.\n",
          stdout);
}

static int parse_format(const char* text, output_format* format) {
    if (strcmp(text, "table") == 0) *format = FORMAT_TABLE;
    else if (strcmp(text, "json") == 0) *format = FORMAT_JSON;
    else if (strcmp(text, "csv") == 0) *format = FORMAT_CSV;
    else return cli_usage(verb, "unknown format '%s' (expected table, json or csv)", text);
    return CLI_OK;
}

/* A run over --max-keys / --max-samples: one line naming the option to raise, exit 1 (the file cannot
 * be sampled within the limits; the code is the runtime's name for it). */
static int limit_error(const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
static int limit_error(const char* format, ...) {
    fprintf(stderr, "gltfanim %s: LIMIT_EXCEEDED: ", verb);
    va_list args;
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fputc('\n', stderr);
    return CLI_INVALID_INPUT;
}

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

/* "T1,T2,...": finite decimal numbers whose float32 value is finite. Returns CLI_OK or a usage error
 * (out == NULL: only checks). */
static int list_times(const char* text, time_list* out) {
    char number[64];
    for (const char* p = text;;) {
        size_t length = strcspn(p, ",");
        double value = 0.0;
        if (length >= sizeof number) return cli_usage(verb, "time '%.20s...' is too long", p);
        memcpy(number, p, length);
        number[length] = '\0';
        if (!cli_parse_double(number, &value) || fabs(value) > FLT_MAX)
            return cli_usage(verb, "times must be finite decimal numbers separated by commas, got '%s' in '%s'", number,
                             text);
        if (out && !times_push(out, (float)value)) {
            fprintf(stderr, "gltfanim %s: out of memory\n", verb);
            return CLI_INVALID_INPUT;
        }
        if (p[length] == '\0') return CLI_OK;
        p += length + 1;
    }
}

static int set_times(sample_options* o, times_mode mode, const char* text, int* times_given) {
    if (*times_given) return cli_usage(verb, "only one of --time, --times and --fps may be given");
    *times_given = 1;
    o->times = mode;
    o->time_list = text;
    if (mode == TIMES_FPS) {
        if (cli_parse_double(text, &o->fps) && o->fps > 0.0 && o->fps <= MAX_FPS) return CLI_OK;
        return cli_usage(verb, "--fps needs a number > 0 and <= %g, got '%s'", MAX_FPS, text);
    }
    if (strcmp(text, "keys") == 0) {
        o->times = TIMES_KEYS;
        return CLI_OK;
    }
    return list_times(text, NULL);
}

enum { OPT_SCENE = 256, OPT_TIMES, OPT_FPS, OPT_FLOAT32, OPT_MAX_SAMPLES, OPT_MAX_KEYS };

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_arguments(int argc, char** argv, sample_options* o) {
    static const struct option options[] = {{"animation", required_argument, NULL, 'a'},
                                            {"scene", required_argument, NULL, OPT_SCENE},
                                            {"time", required_argument, NULL, 't'},
                                            {"times", required_argument, NULL, OPT_TIMES},
                                            {"fps", required_argument, NULL, OPT_FPS},
                                            {"format", required_argument, NULL, 'f'},
                                            {"float32", no_argument, NULL, OPT_FLOAT32},
                                            {"output", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"max-samples", required_argument, NULL, OPT_MAX_SAMPLES},
                                            {"max-keys", required_argument, NULL, OPT_MAX_KEYS},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    int first = 1, times_given = 0, c;
    while ((c = cli_getopt(argc, argv, ":a:t:f:o:qh", options, &first)) != -1) {
        const char* value = cli_optarg();
        int code = CLI_OK;
        unsigned long long count = 0;
        switch (c) {
        case 'h': print_help(); return CLI_OK;
        case 'a': o->animation = value; break;
        case OPT_SCENE:
            code = cli_count_option(verb, "--scene", value, 0x7fffffffull, &count);
            o->scene = (long long)count;
            break;
        case 't':
            if (strchr(value, ',')) return cli_usage(verb, "--time takes one time, got '%s' (use --times)", value);
            code = set_times(o, TIMES_LIST, value, &times_given);
            if (code == CLI_OK && o->times == TIMES_KEYS) code = cli_usage(verb, "--time needs a number, got 'keys'");
            break;
        case OPT_TIMES: code = set_times(o, TIMES_LIST, value, &times_given); break;
        case OPT_FPS: code = set_times(o, TIMES_FPS, value, &times_given); break;
        case 'f': code = parse_format(value, &o->format); break;
        case OPT_FLOAT32: o->float32 = 1; break;
        case 'o': o->output = value; break;
        case 'q': o->quiet = 1; break;
        case OPT_MAX_SAMPLES:
            code = cli_count_option(verb, "--max-samples", value, UINT64_MAX / 2, &o->max_samples);
            break;
        case OPT_MAX_KEYS: code = cli_count_option(verb, "--max-keys", value, UINT64_MAX / 2, &o->max_keys); break;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    int code = cli_one_operand(verb, argc, argv, &o->path);
    return code == CLI_OK ? -1 : code;
}

/* ================================================================================================
 * Times
 * ============================================================================================== */

static int compare_floats(const void* a, const void* b) {
    float x = *(const float*)a, y = *(const float*)b;
    return (x > y) - (x < y);
}

/* Sorts (unless already sorted, the common case: key times increase) and removes duplicates. */
static void times_unique(time_list* list) {
    if (list->count == 0) return;
    int sorted = 1;
    for (size_t i = 1; i < list->count && sorted; i++) sorted = list->values[i - 1] <= list->values[i];
    if (!sorted) qsort(list->values, list->count, sizeof(float), compare_floats);
    size_t kept = 1;
    for (size_t i = 1; i < list->count; i++)
        if (list->values[i] != list->values[kept - 1]) list->values[kept++] = list->values[i];
    list->count = kept;
}

/* The sampler input accessor of channel c, or -1. */
static int32_t channel_input(const ga_animation* a, uint32_t c) {
    int32_t s = a->channels[c].sampler;
    if (s < 0 || (uint32_t)s >= a->sampler_count) return -1;
    return a->samplers[s].input;
}

/* Keys over the channels of animation `a` (a channel's keys: its input accessor's count). */
static uint64_t animation_keys(const ga_document* doc, uint32_t animation) {
    const ga_animation* a = &doc->animations[animation];
    uint64_t keys = 0;
    for (uint32_t c = 0; c < a->channel_count; c++) {
        int32_t input = channel_input(a, c);
        if (input >= 0 && (uint32_t)input < doc->accessor_count) keys += doc->accessors[input].count;
    }
    return keys;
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

/* --fps: 0, 1/F, ... while not beyond the duration; `count` is at most floor(duration * F) + 1. */
static int fps_times(double fps, float duration, size_t count, time_list* out) {
    for (size_t i = 0; i < count; i++) {
        float t = (float)((double)i / fps);
        if (t > duration) break;
        if (!times_push(out, t)) return 0;
    }
    return 1;
}

/* ================================================================================================
 * Number formatting
 * ============================================================================================== */

/* -0 prints as 0 in tables and CSV. */
static double no_negative_zero(double value) { return value == 0.0 ? 0.0 : value; }

/* ================================================================================================
 * JSON and CSV
 * ============================================================================================== */

static const double* node_world(const sampler_state* s, uint32_t node) {
    return s->world + 16 * (size_t)ga_rig_node_slot(s->rig, node);
}

/* The joint matrices of skin `skin` into s->joints: double pass, or the float pass widened. */
static int compute_joints(sampler_state* s, uint32_t skin) {
    if (!s->float32) return ga_skin_joint_matrices_f64(s->rig, skin, s->world, -1, s->joints) == GA_SUCCESS;
    if (ga_skin_joint_matrices(s->rig, skin, s->world32, -1, s->joints32) != GA_SUCCESS) return 0;
    for (size_t e = 0; e < 16 * (size_t)ga_rig_skin_joint_count(s->rig, skin); e++) s->joints[e] = s->joints32[e];
    return 1;
}

/* The value of rig property `property` in the pose, into s->property_value; returns its width. */
static uint32_t property_value(const sampler_state* s, uint32_t property, ga_property_info* info) {
    if (ga_rig_property(s->rig, property, info) != GA_SUCCESS ||
        ga_pose_property(s->rig, &s->pose, property, s->property_value, info->width) != GA_SUCCESS)
        return 0;
    return info->width;
}

/* "properties": one entry per pointer of the run's animation; `value` always a list of numbers. */
static void json_properties(const sampler_state* s) {
    fputs(",\"properties\":[", stdout);
    for (size_t i = 0; i < s->run->property_count; i++) {
        ga_property_info info;
        const uint32_t width = property_value(s, s->run->properties[i], &info);
        fputs(i ? ",{\"pointer\":" : "{\"pointer\":", stdout);
        cli_json_string(stdout, info.pointer, info.pointer_length);
        fputs(",\"value\":", stdout);
        cli_json_floats(stdout, s->property_value, width);
        fputc('}', stdout);
    }
    fputc(']', stdout);
}

static void json_sample(sampler_state* s, float time, int first) {
    fputs(first ? "{\"time\":" : ",{\"time\":", stdout);
    cli_json_float(stdout, time);
    fputs(",\"nodes\":", stdout);
    cli_json_nodes(stdout, s->doc, s->rig, &s->pose, s->world);
    json_properties(s);
    fputs(",\"skins\":[", stdout);
    int printed = 0;
    for (uint32_t skin = 0; skin < s->doc->skin_count; skin++) {
        if (!compute_joints(s, skin)) continue;
        if (printed++) fputc(',', stdout);
        cli_json_skin(stdout, s->doc, skin, s->joints);
    }
    fputs("]}", stdout);
}

static void csv_floats(const float* values, size_t count, const char* separator) {
    for (size_t i = 0; i < count; i++)
        fprintf(stdout, "%s%.9g", i ? separator : "", no_negative_zero((double)values[i]));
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
        fprintf(stdout, "%d,%.9g,%u,", animation, no_negative_zero((double)time), node);
        csv_name(s->doc->nodes[node].name);
        fprintf(stdout, ",%d,", (int)s->doc->nodes[node].parent);
        csv_floats(s->pose.translations + 3 * (size_t)slot, 3, ",");
        fputc(',', stdout);
        csv_floats(s->pose.rotations + 4 * (size_t)slot, 4, ",");
        fputc(',', stdout);
        csv_floats(s->pose.scales + 3 * (size_t)slot, 3, ",");
        const double* world = node_world(s, node);
        for (int e = 0; e < 16; e++) fprintf(stdout, ",%.9g", no_negative_zero(world[e]));
        fputc(',', stdout);
        csv_floats(s->pose.weights + ga_rig_weights_offset(s->rig, slot), ga_rig_weights_count(s->rig, slot), " ");
        fputc('\n', stdout);
    }
}

/* ================================================================================================
 * Table: aligned columns (numbers right-aligned, text left-aligned), 6 significant digits
 * ============================================================================================== */

enum { CELL_BYTES = 40, MAX_COLUMNS = 16 };

typedef struct text_table {
    size_t columns, rows, capacity;
    const char* const* headers;
    const char* align;         /* per column: 'l' or 'r' */
    char (*cells)[CELL_BYTES]; /* rows * columns */
    int optional_last;         /* leave the last column out when all its cells are empty */
    int failed;
} text_table;

static void table_begin(text_table* t, size_t columns, const char* const* headers, const char* align) {
    memset(t, 0, sizeof *t);
    t->columns = columns;
    t->headers = headers;
    t->align = align;
}

static char* table_cell(text_table* t, size_t row, size_t column) { return t->cells[row * t->columns + column]; }

/* Appends a row; returns its index, or SIZE_MAX when out of memory. */
static size_t table_row(text_table* t) {
    if (t->failed) return SIZE_MAX;
    if (t->rows == t->capacity) {
        size_t capacity = t->capacity ? 2 * t->capacity : 32;
        void* cells = realloc(t->cells, capacity * t->columns * CELL_BYTES);
        if (!cells) {
            t->failed = 1;
            return SIZE_MAX;
        }
        t->cells = (char(*)[CELL_BYTES])cells;
        t->capacity = capacity;
    }
    memset(t->cells[t->rows * t->columns], 0, t->columns * CELL_BYTES);
    return t->rows++;
}

static void cell_number(text_table* t, size_t row, size_t column, double value) {
    snprintf(table_cell(t, row, column), CELL_BYTES, "%.6g", no_negative_zero(value));
}

static void cell_text(text_table* t, size_t row, size_t column, const char* text, size_t length) {
    char* cell = table_cell(t, row, column);
    size_t n = length < CELL_BYTES - 1 ? length : CELL_BYTES - 1;
    if (n < length)
        while (n > 0 && ((unsigned char)text[n] & 0xc0) == 0x80) n--; /* cut at a UTF-8 character boundary */
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)text[i];
        cell[i] = c < 0x20 || c == 0x7f ? '?' : (char)c; /* control characters do not reach the terminal */
    }
    cell[n] = '\0';
}

/* A node name, "-" when absent (as `gltfanim inspect` prints it). */
static void cell_name(text_table* t, size_t row, size_t column, ga_string name) {
    if (name.length) cell_text(t, row, column, name.data, name.length);
    else cell_text(t, row, column, "-", 1);
}

/* Display width of UTF-8 text: one column per code point. */
static size_t text_width(const char* text) {
    size_t width = 0;
    for (const unsigned char* p = (const unsigned char*)text; *p; p++) width += (*p & 0xc0) != 0x80;
    return width;
}

static void table_end(text_table* t, const char* indent) {
    size_t widths[MAX_COLUMNS], shown = t->columns;
    int last_used = 0; /* an optional last column (weights) is left out when empty */
    for (size_t r = 0; r < t->rows && !last_used; r++) last_used = table_cell(t, r, t->columns - 1)[0] != '\0';
    if (!last_used && t->optional_last) shown--;
    for (size_t c = 0; c < shown; c++) {
        widths[c] = text_width(t->headers[c]);
        for (size_t r = 0; r < t->rows; r++) {
            size_t w = text_width(table_cell(t, r, c));
            if (w > widths[c]) widths[c] = w;
        }
    }
    for (size_t r = 0; r <= t->rows && !t->failed; r++) {
        fputs(indent, stdout);
        for (size_t c = 0; c < shown; c++) {
            const char* text = r == 0 ? t->headers[c] : table_cell(t, r - 1, c);
            size_t pad = widths[c] - text_width(text);
            if (c) fputs("  ", stdout);
            if (t->align[c] == 'r') fprintf(stdout, "%*s%s", (int)pad, "", text);
            else if (c + 1 == shown) fputs(text, stdout); /* no trailing blanks */
            else fprintf(stdout, "%s%*s", text, (int)pad, "");
        }
        fputc('\n', stdout);
    }
    if (t->failed) fputs("(out of memory: table not printed)\n", stdout);
    free(t->cells);
}

/* Local values: node, name, parent, tx ty tz, rx ry rz rw, sx sy sz, weights. */
static void table_locals(const sampler_state* s) {
    static const char* const headers[] = {"node", "name", "parent", "tx", "ty", "tz", "rx",
                                          "ry",   "rz",   "rw",     "sx", "sy", "sz", "weights"};
    text_table t;
    table_begin(&t, 14, headers, "rlrrrrrrrrrrrl");
    t.optional_last = 1;
    for (uint32_t node = 0; node < s->doc->node_count; node++) {
        size_t row = table_row(&t);
        if (row == SIZE_MAX) break;
        const ga_node* n = &s->doc->nodes[node];
        uint32_t slot = (uint32_t)ga_rig_node_slot(s->rig, node);
        snprintf(table_cell(&t, row, 0), CELL_BYTES, "%u", node);
        cell_name(&t, row, 1, n->name);
        snprintf(table_cell(&t, row, 2), CELL_BYTES, "%d", (int)n->parent);
        for (int i = 0; i < 3; i++)
            cell_number(&t, row, 3 + (size_t)i, s->pose.translations[3 * (size_t)slot + (size_t)i]);
        for (int i = 0; i < 4; i++)
            cell_number(&t, row, 6 + (size_t)i, s->pose.rotations[4 * (size_t)slot + (size_t)i]);
        for (int i = 0; i < 3; i++) cell_number(&t, row, 10 + (size_t)i, s->pose.scales[3 * (size_t)slot + (size_t)i]);
        uint32_t weights = ga_rig_weights_count(s->rig, slot);
        char* cell = table_cell(&t, row, 13);
        const float* w = s->pose.weights + ga_rig_weights_offset(s->rig, slot);
        size_t used = 0;
        for (uint32_t i = 0; i < weights && used + 16 < CELL_BYTES; i++)
            used += (size_t)snprintf(cell + used, CELL_BYTES - used, "%s%.4g", i ? " " : "", no_negative_zero(w[i]));
        if (weights && used + 16 >= CELL_BYTES) snprintf(cell + used, CELL_BYTES - used, " ...");
    }
    table_end(&t, "    ");
}

/* The 12 entries of an affine column-major matrix (the last row is 0 0 0 1), in matrix order. */
static const int affine_entries[12] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14};
static const char* const matrix_headers[] = {"m0", "m1", "m2",  "m4",  "m5",  "m6",
                                             "m8", "m9", "m10", "m12", "m13", "m14"};

static void table_worlds(const sampler_state* s) {
    static const char* headers[14];
    headers[0] = "node";
    headers[1] = "name";
    for (int i = 0; i < 12; i++) headers[2 + i] = matrix_headers[i];
    text_table t;
    table_begin(&t, 14, headers, "rlrrrrrrrrrrrr");
    for (uint32_t node = 0; node < s->doc->node_count; node++) {
        size_t row = table_row(&t);
        if (row == SIZE_MAX) break;
        snprintf(table_cell(&t, row, 0), CELL_BYTES, "%u", node);
        cell_name(&t, row, 1, s->doc->nodes[node].name);
        const double* m = node_world(s, node);
        for (int i = 0; i < 12; i++) cell_number(&t, row, 2 + (size_t)i, m[affine_entries[i]]);
    }
    table_end(&t, "    ");
}

static void table_joints(sampler_state* s) {
    static const char* headers[15];
    headers[0] = "skin";
    headers[1] = "joint";
    headers[2] = "node";
    for (int i = 0; i < 12; i++) headers[3 + i] = matrix_headers[i];
    text_table t;
    table_begin(&t, 15, headers, "rrrrrrrrrrrrrrr");
    for (uint32_t skin = 0; skin < s->doc->skin_count; skin++) {
        if (!compute_joints(s, skin)) continue;
        const ga_skin* k = &s->doc->skins[skin];
        for (uint32_t j = 0; j < k->joint_count; j++) {
            size_t row = table_row(&t);
            if (row == SIZE_MAX) break;
            snprintf(table_cell(&t, row, 0), CELL_BYTES, "%u", skin);
            snprintf(table_cell(&t, row, 1), CELL_BYTES, "%u", j);
            snprintf(table_cell(&t, row, 2), CELL_BYTES, "%u", k->joints[j]);
            for (int i = 0; i < 12; i++)
                cell_number(&t, row, 3 + (size_t)i, s->joints[16 * (size_t)j + (size_t)affine_entries[i]]);
        }
    }
    table_end(&t, "    ");
}

/* One line per property of the run's animation: the pointer (padded to the longest), its values. */
static void table_properties(const sampler_state* s) {
    size_t width = strlen("pointer");
    for (size_t i = 0; i < s->run->property_count; i++) {
        ga_property_info info;
        if (ga_rig_property(s->rig, s->run->properties[i], &info) == GA_SUCCESS && info.pointer_length > width)
            width = info.pointer_length;
    }
    fprintf(stdout, "    %-*s  value\n", (int)width, "pointer");
    for (size_t i = 0; i < s->run->property_count; i++) {
        ga_property_info info;
        const uint32_t count = property_value(s, s->run->properties[i], &info);
        fputs("    ", stdout);
        for (size_t c = 0; c < info.pointer_length; c++) { /* control characters do not reach the terminal */
            const unsigned char ch = (unsigned char)info.pointer[c];
            fputc(ch < 0x20 || ch == 0x7f ? '?' : (int)ch, stdout);
        }
        fprintf(stdout, "%*s", (int)(width - info.pointer_length + 2), "");
        for (uint32_t v = 0; v < count; v++)
            fprintf(stdout, "%s%.6g", v ? " " : "", no_negative_zero((double)s->property_value[v]));
        fputc('\n', stdout);
    }
}

static void table_sample(sampler_state* s, float time) {
    fprintf(stdout, "  t = %.9g s\n  local\n", no_negative_zero((double)time));
    table_locals(s);
    if (s->run->property_count) {
        fputs("  properties\n", stdout);
        table_properties(s);
    }
    fprintf(stdout, "  world%s\n", s->float32 ? " (float32)" : "");
    table_worlds(s);
    if (s->doc->skin_count) {
        fprintf(stdout, "  joint matrices%s\n", s->float32 ? " (float32)" : "");
        table_joints(s);
    }
}

/* ================================================================================================
 * Runs
 * ============================================================================================== */

static void begin_output(const sampler_state* s, const char* path) {
    if (s->format == FORMAT_JSON) {
        fprintf(stdout, "{\"generator\":\"gltfanim %s\",\"file\":", ga_version());
        cli_json_string(stdout, path, strlen(path));
        fprintf(stdout, ",\"scene\":%d,\"runs\":[", (int)s->scene);
    } else if (s->format == FORMAT_CSV) {
        fputs("animation,time,node,name,parent,tx,ty,tz,rx,ry,rz,rw,sx,sy,sz", stdout);
        for (int i = 0; i < 16; i++) fprintf(stdout, ",m%d", i);
        fputs(",weights\n", stdout);
    } else {
        fputs("Columns: t* r* s* local translation, rotation (x y z w), scale; m0..m14 the column-major\n"
              "matrix entries (m3 m7 m11 m15 are 0 0 0 1); names '-' and parent -1 when absent.\n",
              stdout);
    }
}

static void end_output(const sampler_state* s) {
    if (s->format == FORMAT_JSON) fputs("]}\n", stdout);
}

static void begin_run(sampler_state* s, int animation, float duration) {
    if (s->format == FORMAT_CSV) return;
    ga_string name = {"", 0};
    if (animation >= 0) name = s->doc->animations[animation].name;
    if (s->format == FORMAT_TABLE) {
        fputc('\n', stdout);
        if (animation >= 0) {
            fprintf(stdout, "animation %d ", animation);
            if (name.length) {
                fputc('\'', stdout);
                for (size_t i = 0; i < name.length; i++) {
                    unsigned char c = (unsigned char)name.data[i];
                    fputc(c < 0x20 || c == 0x7f ? '?' : (int)c, stdout);
                }
                fputc('\'', stdout);
            } else {
                fputc('-', stdout);
            }
            fprintf(stdout, " (duration %.9g s)\n", (double)duration);
        } else {
            fputs("rest pose\n", stdout);
        }
    } else {
        fputs(s->first_run ? "{\"animation\":" : ",{\"animation\":", stdout);
        fprintf(stdout, "%d", animation >= 0 ? animation : -1);
        fputs(",\"name\":", stdout);
        cli_json_name(stdout, name);
        fputs(",\"duration\":", stdout);
        cli_json_float(stdout, duration);
        fputs(",\"samples\":[", stdout);
    }
    s->first_run = 0;
}

static void end_run(const sampler_state* s) {
    if (s->format == FORMAT_JSON) fputs("]}", stdout);
}

static void emit_sample(sampler_state* s, int animation, float time, int first) {
    /* the printed local values: the runtime's (ga_sample) */
    if (s->run->clip) ga_sample(s->run->clip, time, s->cursor, &s->pose);
    else ga_pose_reset(s->rig, &s->pose);
    const uint32_t n = ga_rig_node_count(s->rig);
    if (s->float32) { /* the runtime's float world pass */
        ga_pose_world(s->rig, &s->pose, s->world32);
        for (size_t e = 0; e < 16 * (size_t)n; e++) s->world[e] = s->world32[e];
    } else { /* the locals again, interpolated in double, and the world composed from them in double */
        if (s->run->raw) ga_sample_raw_f64(s->rig, s->run->raw, (double)time, &s->pose64);
        else ga_pose_f64_reset(s->rig, &s->pose64);
        ga_pose_f64_world(s->rig, &s->pose64, s->world);
    }
    if (s->format == FORMAT_JSON) json_sample(s, time, first);
    else if (s->format == FORMAT_CSV) csv_sample(s, animation, time);
    else table_sample(s, time);
}

static void output_run(sampler_state* s, const run_plan* run) {
    s->run = run;
    s->cursor = NULL;
    if (run->clip) s->cursor = (uint32_t*)calloc(ga_clip_track_count(run->clip) + 1u, sizeof(uint32_t));
    begin_run(s, run->animation, run->duration);
    for (size_t i = 0; i < run->times.count; i++) emit_sample(s, run->animation, run->times.values[i], i == 0);
    end_run(s);
    free(s->cursor);
    s->cursor = NULL;
}

/* ================================================================================================
 * Planning: the runs, their times and the limits, before any output
 * ============================================================================================== */

static ga_string scene_name(const ga_document* doc, uint32_t index) { return doc->scenes[index].name; }

/* The animations to run: all, none (-1), an index or a name. */
static int select_animation(const ga_document* doc, const char* text, int* out) {
    int32_t index = 0;
    int code;
    if (!text || strcmp(text, "all") == 0) {
        *out = ANIMATION_ALL;
        return CLI_OK;
    }
    if (strcmp(text, "none") == 0) {
        *out = ANIMATION_NONE;
        return CLI_OK;
    }
    code = cli_find_animation(verb, doc, NULL, text, &index);
    if (code == CLI_OK) *out = (int)index;
    return code;
}

static int choose_scene(const ga_document* doc, long long requested, int32_t* out) {
    if (requested >= 0) {
        if (requested >= (long long)doc->scene_count) {
            fprintf(stderr, "gltfanim %s: no scene %lld; the file has %u: ", verb, requested, doc->scene_count);
            cli_print_names(stderr, doc->scene_count, scene_name, doc);
            fprintf(stderr, "; try 'gltfanim %s --help'\n", verb);
            return CLI_USAGE;
        }
        *out = (int32_t)requested;
    } else {
        *out = doc->scene >= 0 ? doc->scene : (doc->scene_count > 0 ? 0 : -1);
    }
    return CLI_OK;
}

typedef struct plan {
    run_plan* runs;
    size_t count;
    uint64_t node_samples;
} plan;

static void free_plan(plan* p) {
    for (size_t i = 0; i < p->count; i++) {
        ga_clip_free(p->runs[i].clip);
        ga_raw_clip_free(p->runs[i].raw);
        free(p->runs[i].times.values);
        free(p->runs[i].properties);
    }
    free(p->runs);
}

/* Times of one run, refusing more than `budget` sample times (before generating them for --fps).
 * `raw` is the animation's raw clip, NULL for the rest pose. */
static int run_times(const sample_options* o, const ga_raw_clip* raw, run_plan* run, uint64_t budget, unsigned nodes) {
    if (run->animation < 0 && o->times != TIMES_LIST) return times_push(&run->times, 0.0f) ? CLI_OK : CLI_INVALID_INPUT;
    int ok = 1;
    if (o->times == TIMES_FPS) {
        double count = floor((double)run->duration * o->fps) + 1.0;
        if (count > (double)budget) {
            return limit_error("--fps %g over animation %d (%.9g s) needs %.0f sample times x %u nodes, more than "
                               "--max-samples %llu; raise --max-samples or lower --fps",
                               o->fps, run->animation, (double)run->duration, count, nodes, o->max_samples);
        }
        ok = fps_times(o->fps, run->duration, (size_t)count, &run->times);
    } else if (o->times == TIMES_LIST) {
        int code = list_times(o->time_list, &run->times);
        if (code != CLI_OK) return code;
    } else {
        ok = key_times(raw, &run->times);
    }
    if (ok) return CLI_OK;
    fprintf(stderr, "gltfanim %s: out of memory\n", verb);
    return CLI_INVALID_INPUT;
}

/* The rig properties that the pointer channels of the run's animation target, each once, in order of
 * first appearance among its channels. `seen` has ga_rig_property_count entries, zero before the first
 * run; `stamp` differs per run. */
static int run_properties(const ga_document* doc, const ga_rig* rig, run_plan* run, uint32_t* seen, uint32_t stamp) {
    const ga_animation* a = &doc->animations[run->animation];
    run->properties = (uint32_t*)malloc(((size_t)a->channel_count + 1) * sizeof(uint32_t));
    if (!run->properties) return 0;
    char* text = NULL;
    size_t capacity = 0;
    for (uint32_t c = 0; c < a->channel_count; c++) {
        const ga_string* pointer = &a->channels[c].pointer;
        if (a->channels[c].path != GA_PATH_POINTER || !pointer->data || pointer->length == 0) continue;
        if (pointer->length + 1 > capacity) { /* ga_rig_find_property takes NUL-terminated text */
            capacity = 2 * pointer->length + 1;
            char* grown = (char*)realloc(text, capacity);
            if (!grown) {
                free(text);
                return 0;
            }
            text = grown;
        }
        memcpy(text, pointer->data, pointer->length);
        text[pointer->length] = '\0';
        const int32_t property = strlen(text) == pointer->length ? ga_rig_find_property(rig, text) : -1;
        if (property < 0 || seen[property] == stamp) continue;
        seen[property] = stamp;
        run->properties[run->property_count++] = (uint32_t)property;
    }
    free(text);
    return 1;
}

static int make_plan(const sample_options* o, const ga_document* doc, const ga_rig* rig, int selection, plan* p) {
    const uint32_t first = selection >= 0 ? (uint32_t)selection : 0;
    const uint32_t last = selection >= 0 ? first + 1 : (selection == ANIMATION_ALL ? doc->animation_count : 0);
    /* Keys first: they are known from the accessor counts without decoding anything. */
    uint64_t keys = 0;
    for (uint32_t a = first; a < last; a++) keys += animation_keys(doc, a);
    if (keys > o->max_keys) {
        return limit_error("%u selected animation%s %s %llu keys in all over the channels, more than --max-keys %llu; "
                           "raise --max-keys or select fewer with --animation",
                           last - first, last - first == 1 ? "" : "s", last - first == 1 ? "has" : "have",
                           (unsigned long long)keys, o->max_keys);
    }
    size_t count = last > first ? last - first : 1; /* no animation: one rest-pose run */
    p->runs = (run_plan*)calloc(count, sizeof *p->runs);
    if (!p->runs) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    const uint64_t nodes = ga_rig_node_count(rig) ? ga_rig_node_count(rig) : 1;
    uint32_t* seen = (uint32_t*)calloc((size_t)ga_rig_property_count(rig) + 1, sizeof(uint32_t));
    if (!seen) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    int ok = 1;
    for (size_t i = 0; i < count; i++) {
        run_plan* run = &p->runs[p->count++];
        run->animation = last > first ? (int)(first + i) : ANIMATION_NONE;
        if (ok && run->animation >= 0) ok = run_properties(doc, rig, run, seen, (uint32_t)i + 1);
    }
    free(seen);
    if (!ok) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    for (size_t i = 0; i < count; i++) {
        run_plan* run = &p->runs[i];
        ga_raw_clip* raw = NULL;
        if (run->animation >= 0) { /* the decoded keys (bounded by the runtime's memory limit), then the clip */
            ga_result result = ga_raw_clip_create(doc, (uint32_t)run->animation, NULL, &raw);
            if (result == GA_SUCCESS) result = ga_clip_create_from_raw(rig, raw, NULL, &run->clip);
            if (result != GA_SUCCESS) {
                fprintf(stderr, "gltfanim %s: cannot build animation %d: %s\n", verb, run->animation,
                        ga_result_string(result));
                ga_raw_clip_free(raw);
                return CLI_INVALID_INPUT;
            }
            run->duration = ga_clip_duration(run->clip);
        }
        uint64_t budget = (o->max_samples - p->node_samples) / nodes;
        int code = run_times(o, raw, run, budget, (unsigned)nodes);
        if (o->float32) ga_raw_clip_free(raw);
        else run->raw = raw;
        if (code != CLI_OK) return code;
        p->node_samples += (uint64_t)run->times.count * nodes;
        if (p->node_samples > o->max_samples) {
            return limit_error("%llu node samples (sample times x %llu nodes) up to animation %d, more than "
                               "--max-samples %llu; raise --max-samples or sample fewer times or animations",
                               (unsigned long long)p->node_samples, (unsigned long long)nodes, run->animation,
                               o->max_samples);
        }
    }
    return CLI_OK;
}

static int allocate_state(sampler_state* s) {
    size_t nodes = ga_rig_node_count(s->rig), joints = 1;
    if (!nodes) nodes = 1;
    for (uint32_t k = 0; k < ga_rig_skin_count(s->rig); k++)
        if (ga_rig_skin_joint_count(s->rig, k) > joints) joints = ga_rig_skin_joint_count(s->rig, k);
    size_t bytes = ga_pose_bytes(s->rig);
    s->pose_memory = aligned_alloc(16, bytes ? (bytes + 15u) & ~(size_t)15u : 16);
    s->world32 = (float*)malloc(16 * sizeof(float) * nodes);
    s->world = (double*)malloc(16 * sizeof(double) * nodes);
    s->joints32 = (float*)malloc(16 * sizeof(float) * joints);
    s->joints = (double*)malloc(16 * sizeof(double) * joints);
    size_t widest = 1;
    for (uint32_t i = 0; i < ga_rig_property_count(s->rig); i++) {
        ga_property_info info;
        if (ga_rig_property(s->rig, i, &info) == GA_SUCCESS && info.width > widest) widest = info.width;
    }
    s->property_value = (float*)malloc(widest * sizeof(float));
    if (!s->pose_memory || !s->world32 || !s->world || !s->joints32 || !s->joints || !s->property_value) return 0;
    if (!s->float32 && ga_pose_f64_create(s->rig, NULL, &s->pose64) != GA_SUCCESS) return 0;
    return ga_pose_init(s->rig, s->pose_memory, bytes, &s->pose) == GA_SUCCESS;
}

static int run(const sample_options* o, const ga_document* doc) {
    sampler_state s;
    memset(&s, 0, sizeof s);
    s.doc = doc;
    s.format = o->format;
    s.float32 = o->float32;
    s.first_run = 1;
    int selection = ANIMATION_ALL;
    int code = select_animation(doc, o->animation, &selection);
    if (code == CLI_OK) code = choose_scene(doc, o->scene, &s.scene);
    if (code != CLI_OK) return code;
    ga_rig* rig = NULL;
    if (ga_rig_create(doc, NULL, &rig) != GA_SUCCESS) {
        fprintf(stderr, "gltfanim %s: cannot build the node hierarchy\n", verb);
        return CLI_INVALID_INPUT;
    }
    s.rig = rig;
    plan p;
    memset(&p, 0, sizeof p);
    code = make_plan(o, doc, rig, selection, &p);
    if (code == CLI_OK && !allocate_state(&s)) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        code = CLI_INVALID_INPUT;
    }
    cli_output output;
    if (code == CLI_OK) code = cli_output_begin(verb, o->output, &output);
    if (code == CLI_OK) {
        begin_output(&s, o->path);
        for (size_t i = 0; i < p.count; i++) output_run(&s, &p.runs[i]);
        end_output(&s);
        code = cli_output_end(verb, &output, code);
    }
    free_plan(&p);
    free(s.pose_memory);
    ga_pose_f64_destroy(NULL, &s.pose64);
    free(s.world32);
    free(s.world);
    free(s.joints32);
    free(s.joints);
    free(s.property_value);
    ga_rig_free(rig);
    return code;
}

int cli_sample(int argc, char** argv) {
    sample_options o;
    memset(&o, 0, sizeof o);
    o.scene = -1;
    o.max_samples = DEFAULT_MAX_SAMPLES;
    o.max_keys = DEFAULT_MAX_KEYS;
    int code = parse_arguments(argc, argv, &o);
    if (code >= 0) return code;
    ga_document* doc = NULL;
    code = cli_load(o.path, NULL, 0, &doc); /* sample prints errors only; -q is accepted for consistency */
    if (code == CLI_OK) code = run(&o, doc);
    ga_document_free(doc);
    return code;
}
