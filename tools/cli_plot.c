/* gltfanim plot FILE: draws an animation as SVG (tools/svg_plot.c). One panel per channel with its
 * components over time, keys marked, every interpolation drawn by sampling the runtime densely (the
 * curve between keys is what a player shows, not a line joining the keys); rotations as Euler angles or
 * quaternion components. Optionally trails (world positions of nodes over the clip in a side, top or
 * front view) and a diff overlay: another file's curves dashed over the first's, with the band between
 * them filled and the world-space error of ga_diff over time in its own panel. */
#include "cli.h"
#include "svg_plot.h"

#include <float.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char verb[] = "plot";

#define PLOT_PI 3.14159265358979323846

enum {
    DEFAULT_WIDTH = 960,
    DEFAULT_SAMPLES = 400,
    DEFAULT_MAX_PANELS = 48,
    MAX_TIMES = 100000,   /* dense samples plus key times in the window */
    MAX_POINTS = 4000000, /* plotted values (times x components over the panels): bounds the SVG size */
    MAX_TRAILS = 8,
    HEADER_HEIGHT = 78,
    PANEL_TITLE = 24,
    PANEL_BOTTOM = 40,
    PANEL_DEFAULT_HEIGHT = 150,
    PANEL_MIN_HEIGHT = 50,
    MARGIN_LEFT = 84,
    MARGIN_RIGHT = 36
};

typedef enum trail_view { TRAIL_NONE, TRAIL_SIDE, TRAIL_TOP, TRAIL_FRONT } trail_view;

typedef struct plot_args {
    const char* path;
    const char* output;
    const char* animation;            /* selector; NULL = 0 */
    const char* nodes;                /* comma-separated names or indices; NULL = all */
    unsigned channels;                /* bit per ga_path (translation .. weights); 0 = all */
    double from, to;                  /* to < 0: the clip's end */
    unsigned long long width, height; /* height 0: as needed */
    const svg_theme* theme;
    int quaternion; /* rotations as x y z w instead of Euler angles */
    trail_view trail;
    const char* diff_path;
    const char* diff_animation; /* NULL: the same selector */
    uint32_t match;
    unsigned long long samples;
    unsigned long long max_panels;
    int quiet;
} plot_args;

/* One side of the plot (the file, or the --diff file): document, rig, clip, pose. */
typedef struct plot_side {
    ga_document* doc;
    int32_t animation;
    ga_raw_clip* raw;
    ga_rig* rig;
    ga_clip* clip;
    ga_pose pose;
    uint32_t* cursor;
    double* world;
} plot_side;

/* One channel panel. */
typedef struct plot_panel {
    uint32_t track; /* raw track of side A */
    int32_t node;
    ga_path path;
    uint32_t components; /* plotted values per time */
    double* values;      /* time_count x components: side A */
    double* other;       /* side B (--diff), or NULL */
    int32_t node_b;      /* B's partner node, -1 without */
    const ga_diff_node* diff;
} plot_panel;

/* One trail: the world position of a node. */
typedef struct plot_trail {
    int32_t node;
    int32_t node_b;
    double* xyz;   /* time_count x 3, side A */
    double* xyz_b; /* side B or NULL */
    double length; /* path length (to pick the nodes that move) */
} plot_trail;

typedef struct plot_state {
    const plot_args* args;
    plot_side a, b;
    int has_b;
    double from, to;
    double* times;
    size_t time_count;
    plot_panel* panels;
    size_t panel_count, panels_left_out;
    plot_trail* trails;
    size_t trail_count;
    ga_diff_report* diff;
    uint8_t* selected; /* per node of A: chosen by --nodes (all when --nodes is absent) */
} plot_state;

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static void print_help(void) {
    fputs("Usage: gltfanim plot FILE [-o OUT.svg] [-a N|NAME] [--nodes LIST] [--channels LIST]\n"
          "                     [--from T] [--to T] [--size WxH] [--theme light|dark]\n"
          "                     [--rotation euler|quaternion] [--trail side|top|front]\n"
          "                     [--diff OTHER [--diff-animation M] [--match index|name]]\n"
          "                     [--samples N] [--max-panels N] [-q]\n"
          "\n"
          "Draws one animation of a glTF file as an SVG: one panel per channel (a node's translation,\n"
          "rotation, scale or morph weights) with its components over time on a shared time axis,\n"
          "keys marked with dots. Curves are drawn by sampling the runtime densely (--samples times\n"
          "plus every key time, and for STEP the instant before each key), so STEP, LINEAR and\n"
          "CUBICSPLINE show what a player shows between the keys. Rotations are Euler angles in\n"
          "degrees, order XYZ (R = Rx Ry Rz, three.js's default), unwrapped over time; or the\n"
          "quaternion's x y z w with --rotation quaternion.\n"
          "\n"
          "Options:\n"
          "  -a, --animation SEL   the animation: an index or a name (default 0)\n"
          "  --nodes LIST          comma-separated node names or indices (default: every node)\n"
          "  --channels LIST       some of translation,rotation,scale,weights (default: all)\n"
          "  --from T, --to T      the time window in seconds (default: 0 to the clip's end)\n"
          "  --size WxH            image size in pixels (default 960 x as tall as the panels need;\n"
          "                        200 <= W <= 20000, H = 0 or 200 <= H <= 200000)\n"
          "  --theme THEME         light (default) or dark\n"
          "  --rotation MODE       euler (default) or quaternion\n"
          "  --trail VIEW          also draw the world positions of the nodes over the window: side\n"
          "                        (z right, y up), top (x right, -z up) or front (x right, y up), one\n"
          "                        scale on both axes; the --nodes, else the 8 that move the most\n"
          "  --diff OTHER          overlay OTHER's curves (dashed) for the same nodes, fill the band\n"
          "                        between the two, and plot the world-space error of 'gltfanim diff'\n"
          "                        (position at the node origin and shell points) over time\n"
          "  --diff-animation SEL  OTHER's animation (default: the selector of --animation)\n"
          "  --match MODE          index (default) or name: how OTHER's nodes are matched\n"
          "  --samples N           dense samples over the window (2 <= N <= 20000; default 400)\n"
          "  --max-panels N        draw at most N channel panels (default 48); the others are named\n"
          "                        in a note (use --nodes or --channels to choose)\n"
          "  -o, --output OUT      write the SVG to OUT (replaced atomically, only on success)\n"
          "  -q, --quiet           no notes on stderr\n"
          "  -h, --help            show this help and exit\n"
          "\n"
          "Exit status: 0 success, 1 the file could not be loaded or plotted, 2 usage error.\n",
          stdout);
}

enum {
    OPT_NODES = 256,
    OPT_CHANNELS,
    OPT_FROM,
    OPT_TO,
    OPT_SIZE,
    OPT_THEME,
    OPT_ROTATION,
    OPT_TRAIL,
    OPT_DIFF,
    OPT_DIFF_ANIMATION,
    OPT_MATCH,
    OPT_SAMPLES,
    OPT_MAX_PANELS
};

static int parse_channels(const char* text, unsigned* out) {
    static const char* const names[] = {"translation", "rotation", "scale", "weights"};
    *out = 0;
    for (const char* p = text;;) {
        const size_t length = strcspn(p, ",");
        int found = 0;
        for (unsigned i = 0; i < 4; i++)
            if (strlen(names[i]) == length && strncmp(names[i], p, length) == 0) {
                *out |= 1u << i;
                found = 1;
            }
        if (!found)
            return cli_usage(verb,
                             "unknown channel '%.*s' in --channels (expected translation, rotation, scale, weights)",
                             (int)length, p);
        if (p[length] == '\0') return CLI_OK;
        p += length + 1;
    }
}

static int parse_size(const char* text, unsigned long long* width, unsigned long long* height) {
    const char* x = strchr(text, 'x');
    char w[32], h[32];
    const size_t wl = x ? (size_t)(x - text) : 0;
    if (!x || wl == 0 || wl >= sizeof w || strlen(x + 1) == 0 || strlen(x + 1) >= sizeof h)
        return cli_usage(verb, "--size needs WxH (e.g. 960x0), got '%s'", text);
    memcpy(w, text, wl);
    w[wl] = '\0';
    strcpy(h, x + 1);
    if (strspn(w, "0123456789") != strlen(w) || strspn(h, "0123456789") != strlen(h))
        return cli_usage(verb, "--size needs WxH (e.g. 960x0), got '%s'", text);
    *width = strtoull(w, NULL, 10);
    *height = strtoull(h, NULL, 10);
    if (*width < 200 || *width > 20000 || (*height != 0 && (*height < 200 || *height > 200000)))
        return cli_usage(verb, "--size: W must be in [200, 20000] and H 0 or in [200, 200000], got '%s'", text);
    return CLI_OK;
}

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_arguments(int argc, char** argv, plot_args* o) {
    static const struct option options[] = {{"animation", required_argument, NULL, 'a'},
                                            {"nodes", required_argument, NULL, OPT_NODES},
                                            {"channels", required_argument, NULL, OPT_CHANNELS},
                                            {"from", required_argument, NULL, OPT_FROM},
                                            {"to", required_argument, NULL, OPT_TO},
                                            {"size", required_argument, NULL, OPT_SIZE},
                                            {"theme", required_argument, NULL, OPT_THEME},
                                            {"rotation", required_argument, NULL, OPT_ROTATION},
                                            {"trail", required_argument, NULL, OPT_TRAIL},
                                            {"diff", required_argument, NULL, OPT_DIFF},
                                            {"diff-animation", required_argument, NULL, OPT_DIFF_ANIMATION},
                                            {"match", required_argument, NULL, OPT_MATCH},
                                            {"samples", required_argument, NULL, OPT_SAMPLES},
                                            {"max-panels", required_argument, NULL, OPT_MAX_PANELS},
                                            {"output", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":a:o:qh", options, &first)) != -1) {
        const char* value = cli_optarg();
        int code = CLI_OK;
        switch (c) {
        case 'h': print_help(); return CLI_OK;
        case 'a': o->animation = value; break;
        case OPT_NODES:
            if (!value[0]) code = cli_usage(verb, "--nodes needs a list of node names or indices");
            o->nodes = value;
            break;
        case OPT_CHANNELS: code = parse_channels(value, &o->channels); break;
        case OPT_FROM: code = cli_number_option(verb, "--from", value, 0.0, FLT_MAX, &o->from); break;
        case OPT_TO: code = cli_number_option(verb, "--to", value, 0.0, FLT_MAX, &o->to); break;
        case OPT_SIZE: code = parse_size(value, &o->width, &o->height); break;
        case OPT_THEME:
            if (strcmp(value, "light") == 0) o->theme = svg_theme_light();
            else if (strcmp(value, "dark") == 0) o->theme = svg_theme_dark();
            else code = cli_usage(verb, "unknown --theme '%s' (expected light or dark)", value);
            break;
        case OPT_ROTATION:
            if (strcmp(value, "euler") == 0) o->quaternion = 0;
            else if (strcmp(value, "quaternion") == 0) o->quaternion = 1;
            else code = cli_usage(verb, "unknown --rotation '%s' (expected euler or quaternion)", value);
            break;
        case OPT_TRAIL:
            if (strcmp(value, "side") == 0) o->trail = TRAIL_SIDE;
            else if (strcmp(value, "top") == 0) o->trail = TRAIL_TOP;
            else if (strcmp(value, "front") == 0) o->trail = TRAIL_FRONT;
            else code = cli_usage(verb, "unknown --trail '%s' (expected side, top or front)", value);
            break;
        case OPT_DIFF: o->diff_path = value; break;
        case OPT_DIFF_ANIMATION: o->diff_animation = value; break;
        case OPT_MATCH:
            if (strcmp(value, "index") == 0) o->match = GA_DIFF_MATCH_INDEX;
            else if (strcmp(value, "name") == 0) o->match = GA_DIFF_MATCH_NAME;
            else code = cli_usage(verb, "unknown --match '%s' (expected index or name)", value);
            break;
        case OPT_SAMPLES:
            code = cli_count_option(verb, "--samples", value, 20000, &o->samples);
            if (code == CLI_OK && o->samples < 2)
                code = cli_usage(verb, "--samples must be at least 2, got '%s'", value);
            break;
        case OPT_MAX_PANELS:
            code = cli_count_option(verb, "--max-panels", value, 10000, &o->max_panels);
            if (code == CLI_OK && o->max_panels < 1)
                code = cli_usage(verb, "--max-panels must be at least 1, got '%s'", value);
            break;
        case 'o':
            o->output = value;
            if (!value[0]) code = cli_usage(verb, "-o needs a file name");
            break;
        case 'q': o->quiet = 1; break;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    int code = cli_one_operand(verb, argc, argv, &o->path);
    if (code != CLI_OK) return code;
    if (o->to >= 0.0 && o->to <= o->from)
        return cli_usage(verb, "--to (%g) must be later than --from (%g)", o->to, o->from);
    if ((o->diff_animation || o->match) && !o->diff_path)
        return cli_usage(verb, "%s needs --diff", o->diff_animation ? "--diff-animation" : "--match");
    return -1;
}

/* ================================================================================================
 * Loading
 * ============================================================================================== */

static void note_diagnostic(void* user, const ga_diagnostic* d) {
    if (d->severity != GA_SEVERITY_ERROR) return;
    (*(unsigned*)user)++;
    fprintf(stderr, "gltfanim %s: %s: %s\n", verb, d->code, d->message);
}

/* Loads a side: only errors that fail the load are printed (as `diff` does). */
static void count_load_diagnostic(void* user, const ga_diagnostic* d) {
    if (d->severity != GA_SEVERITY_ERROR) return;
    if (!ga_diagnostic_blocks_loading(d)) {
        (*(unsigned*)user)++;
        return;
    }
    fprintf(stderr, "error: %s", d->code);
    if (d->pointer) fprintf(stderr, " at %s", d->pointer[0] ? d->pointer : "(root)");
    else if (d->offset >= 0) fprintf(stderr, " at offset %lld", (long long)d->offset);
    fprintf(stderr, ": %s\n", d->message);
}

static int open_side(const plot_args* o, const char* path, const char* selector, plot_side* side) {
    unsigned reported = 0;
    ga_load_options load;
    memset(&load, 0, sizeof load);
    load.diagnostic = count_load_diagnostic;
    load.diagnostic_user = &reported;
    ga_result result = ga_load_file(&load, path, &side->doc);
    if (result != GA_SUCCESS) {
        fprintf(stderr, "error: cannot load %s: %s\n", path, ga_result_string(result));
        return CLI_INVALID_INPUT;
    }
    if (reported && !o->quiet)
        fprintf(stderr,
                "note: %s has %u validation errors that do not block loading ('gltfanim validate' lists them)\n", path,
                reported);
    if (side->doc->animation_count == 0) {
        fprintf(stderr, "gltfanim %s: %s has no animations to plot\n", verb, path);
        return CLI_INVALID_INPUT;
    }
    int code = cli_find_animation(verb, side->doc, path, selector ? selector : "0", &side->animation);
    if (code != CLI_OK) return code;
    result = ga_rig_create(side->doc, NULL, &side->rig);
    if (result == GA_SUCCESS) result = ga_raw_clip_create(side->doc, (uint32_t)side->animation, NULL, &side->raw);
    if (result == GA_SUCCESS) result = ga_clip_create_from_raw(side->rig, side->raw, NULL, &side->clip);
    if (result == GA_SUCCESS) result = ga_pose_create(side->rig, NULL, &side->pose);
    if (result != GA_SUCCESS) {
        fprintf(stderr, "gltfanim %s: cannot sample %s: %s\n", verb, path, ga_result_string(result));
        return CLI_INVALID_INPUT;
    }
    const uint32_t slots = ga_rig_node_count(side->rig);
    side->cursor = (uint32_t*)calloc(ga_clip_track_count(side->clip) + 1u, sizeof(uint32_t));
    side->world = (double*)malloc(sizeof(double) * 16u * (slots ? slots : 1u));
    if (!side->cursor || !side->world) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    return CLI_OK;
}

static void close_side(plot_side* side) {
    free(side->world);
    free(side->cursor);
    ga_pose_destroy(NULL, &side->pose);
    ga_clip_free(side->clip);
    ga_raw_clip_free(side->raw);
    ga_rig_free(side->rig);
    ga_document_free(side->doc);
}

/* --nodes: names (first) or indices; every node when absent. */
static int select_nodes(const plot_args* o, const ga_document* doc, uint8_t* selected) {
    memset(selected, o->nodes ? 0 : 1, doc->node_count ? doc->node_count : 1);
    if (!o->nodes) return CLI_OK;
    for (const char* p = o->nodes;;) {
        const size_t length = strcspn(p, ",");
        int found = 0;
        for (uint32_t i = 0; i < doc->node_count; i++) {
            const ga_string name = doc->nodes[i].name;
            if (length && name.length == length && memcmp(name.data, p, length) == 0) {
                selected[i] = 1;
                found = 1;
            }
        }
        if (!found && length && length <= 9 && strspn(p, "0123456789") >= length) {
            const unsigned long long index = strtoull(p, NULL, 10);
            if (index < doc->node_count) {
                selected[index] = 1;
                found = 1;
            }
        }
        if (!found)
            return cli_usage(verb, "no node '%.*s' (by name or index) in %s; it has %u nodes", (int)length, p, o->path,
                             doc->node_count);
        if (p[length] == '\0') return CLI_OK;
        p += length + 1;
    }
}

/* ================================================================================================
 * Sampling
 * ============================================================================================== */

static int compare_doubles(const void* left, const void* right) {
    const double a = *(const double*)left, b = *(const double*)right;
    return (a > b) - (a < b);
}

/* The dense times: `samples` evenly over [from, to], every key time inside, and for STEP tracks the
 * float just before each key (where the held value ends). Sorted, distinct, as float32 values. */
static int plan_times(plot_state* s) {
    const ga_raw_clip* raw = s->a.raw;
    size_t capacity = (size_t)s->args->samples;
    for (uint32_t t = 0; t < raw->track_count; t++) {
        const ga_raw_track* track = &raw->tracks[t];
        capacity += (size_t)track->key_count * (track->interpolation == GA_INTERPOLATION_STEP ? 2u : 1u);
        if (capacity > 4u * (size_t)MAX_TIMES + (size_t)s->args->samples) break;
    }
    /* the union is counted below; the candidates only bound the scratch array */
    if (capacity > 64u * (size_t)MAX_TIMES) capacity = 64u * (size_t)MAX_TIMES;
    double* times = (double*)malloc(capacity * sizeof(double));
    if (!times) return 0;
    size_t count = 0;
    for (unsigned long long i = 0; i < s->args->samples; i++)
        times[count++] = (double)(float)(s->from + (s->to - s->from) * (double)i / (double)(s->args->samples - 1));
    for (uint32_t t = 0; t < raw->track_count; t++) {
        const ga_raw_track* track = &raw->tracks[t];
        for (uint32_t k = 0; k < track->key_count; k++) {
            const float key = track->times[k];
            if ((double)key < s->from || (double)key > s->to) continue;
            if (count + 2 > capacity) { /* more key times than can be drawn: sort and fold duplicates */
                qsort(times, count, sizeof(double), compare_doubles);
                size_t kept = 0;
                for (size_t i = 0; i < count; i++)
                    if (kept == 0 || times[i] != times[kept - 1]) times[kept++] = times[i];
                count = kept;
                if (count + 2 > capacity) {
                    free(times);
                    fprintf(stderr,
                            "gltfanim %s: LIMIT_EXCEEDED: more than %d distinct key times in the window; narrow it "
                            "with --from and --to\n",
                            verb, MAX_TIMES);
                    return -1;
                }
            }
            times[count++] = key;
            if (track->interpolation == GA_INTERPOLATION_STEP && k > 0) {
                const float before = nextafterf(key, -FLT_MAX);
                if ((double)before >= s->from) times[count++] = before;
            }
        }
    }
    qsort(times, count, sizeof(double), compare_doubles);
    size_t kept = 0;
    for (size_t i = 0; i < count; i++)
        if (kept == 0 || times[i] != times[kept - 1]) times[kept++] = times[i];
    if (kept > MAX_TIMES) {
        free(times);
        fprintf(stderr,
                "gltfanim %s: LIMIT_EXCEEDED: %zu sample times (more than %d) in the window; narrow it with --from "
                "and --to\n",
                verb, kept, MAX_TIMES);
        return -1;
    }
    s->times = times;
    s->time_count = kept;
    return 1;
}

/* Euler angles in degrees, order XYZ (R = Rx Ry Rz), of a unit quaternion: three.js's
 * Euler.setFromRotationMatrix for 'XYZ'. */
static void quaternion_to_euler(const float* q, double* out) {
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double m11 = 1 - 2 * (y * y + z * z), m12 = 2 * (x * y - w * z), m13 = 2 * (x * z + w * y);
    const double m22 = 1 - 2 * (x * x + z * z), m23 = 2 * (y * z - w * x);
    const double m32 = 2 * (y * z + w * x), m33 = 1 - 2 * (x * x + y * y);
    const double clamped = m13 < -1 ? -1 : (m13 > 1 ? 1 : m13);
    const double degrees = 180.0 / PLOT_PI;
    out[1] = asin(clamped) * degrees;
    if (fabs(m13) < 0.9999999) {
        out[0] = atan2(-m23, m33) * degrees;
        out[2] = atan2(-m12, m11) * degrees;
    } else {
        out[0] = atan2(m32, m22) * degrees;
        out[2] = 0.0;
    }
}

/* The plotted values of `path` at rig slot `slot` of a pose (components of the panel). */
static void read_values(const plot_args* o, const plot_side* side, int32_t node, ga_path path, uint32_t components,
                        double* out) {
    for (uint32_t c = 0; c < components; c++) out[c] = NAN;
    if (node < 0) return;
    const int32_t slot = ga_rig_node_slot(side->rig, (uint32_t)node);
    if (slot < 0) return;
    const size_t s = (size_t)slot;
    switch (path) {
    case GA_PATH_TRANSLATION:
        for (int c = 0; c < 3; c++) out[c] = side->pose.translations[3 * s + (size_t)c];
        break;
    case GA_PATH_SCALE:
        for (int c = 0; c < 3; c++) out[c] = side->pose.scales[3 * s + (size_t)c];
        break;
    case GA_PATH_ROTATION:
        if (o->quaternion)
            for (int c = 0; c < 4; c++) out[c] = side->pose.rotations[4 * s + (size_t)c];
        else quaternion_to_euler(side->pose.rotations + 4 * s, out);
        break;
    case GA_PATH_WEIGHTS: {
        const uint32_t n = ga_rig_weights_count(side->rig, (uint32_t)slot);
        const float* w =
            side->pose.weights ? side->pose.weights + ga_rig_weights_offset(side->rig, (uint32_t)slot) : NULL;
        for (uint32_t c = 0; c < components && c < n && w; c++) out[c] = w[c];
        break;
    }
    default: break;
    }
}

/* Euler angles jump by 360 degrees where they wrap: shift each value to within 180 of the one before;
 * `reference` (may be NULL) is a series whose first values the first ones are aligned with. */
static void unwrap(double* values, size_t count, uint32_t components, const double* reference) {
    for (uint32_t c = 0; c < components; c++) {
        double previous = reference ? reference[c] : NAN;
        for (size_t i = 0; i < count; i++) {
            double* v = &values[i * components + c];
            if (!isfinite(*v)) continue;
            if (isfinite(previous)) *v -= 360.0 * round((*v - previous) / 360.0);
            previous = *v;
        }
    }
}

static int partner_of(const plot_state* s, int32_t node) {
    if (!s->diff) return -1;
    for (uint32_t i = 0; i < s->diff->node_count; i++)
        if (s->diff->nodes[i].node_a == node) return s->diff->nodes[i].node_b;
    return -1;
}

static const ga_diff_node* diff_of(const plot_state* s, int32_t node) {
    if (!s->diff) return NULL;
    for (uint32_t i = 0; i < s->diff->node_count; i++)
        if (s->diff->nodes[i].node_a == node) return &s->diff->nodes[i];
    return NULL;
}

static int compare_panels(const void* left, const void* right) {
    const plot_panel* a = (const plot_panel*)left;
    const plot_panel* b = (const plot_panel*)right;
    if (a->node != b->node) return a->node < b->node ? -1 : 1;
    return (a->path > b->path) - (a->path < b->path);
}

/* The channel panels: the clip's tracks on the chosen nodes and channels, by node, then path. */
static int plan_panels(plot_state* s) {
    const ga_raw_clip* raw = s->a.raw;
    s->panels = (plot_panel*)calloc(raw->track_count + 1u, sizeof(plot_panel));
    if (!s->panels) return 0;
    for (uint32_t t = 0; t < raw->track_count; t++) {
        const ga_raw_track* track = &raw->tracks[t];
        if (track->node < 0 || !s->selected[track->node] || (unsigned)track->path > GA_PATH_WEIGHTS) continue;
        if (s->args->channels && !(s->args->channels & (1u << track->path))) continue;
        plot_panel* p = &s->panels[s->panel_count++];
        p->track = t;
        p->node = track->node;
        p->path = track->path;
        p->components = track->path == GA_PATH_ROTATION  ? (s->args->quaternion ? 4u : 3u)
                        : track->path == GA_PATH_WEIGHTS ? track->components
                                                         : 3u;
        p->node_b = partner_of(s, track->node);
        p->diff = diff_of(s, track->node);
    }
    if (s->panel_count > 1) qsort(s->panels, s->panel_count, sizeof *s->panels, compare_panels);
    if (s->panel_count > s->args->max_panels) {
        s->panels_left_out = s->panel_count - (size_t)s->args->max_panels;
        s->panel_count = (size_t)s->args->max_panels;
    }
    uint64_t points = 0;
    for (size_t i = 0; i < s->panel_count; i++) points += (uint64_t)s->panels[i].components * s->time_count;
    if (points * (s->has_b ? 2u : 1u) > MAX_POINTS) {
        fprintf(stderr,
                "gltfanim %s: LIMIT_EXCEEDED: %llu values to draw (more than %d); choose fewer with --nodes, "
                "--channels, --samples or --from/--to\n",
                verb, (unsigned long long)points, MAX_POINTS);
        return -1;
    }
    for (size_t i = 0; i < s->panel_count; i++) {
        plot_panel* p = &s->panels[i];
        p->values = (double*)malloc(sizeof(double) * p->components * s->time_count);
        if (!p->values) return 0;
        if (s->has_b) {
            p->other = (double*)malloc(sizeof(double) * p->components * s->time_count);
            if (!p->other) return 0;
        }
    }
    return 1;
}

static int plan_trails(plot_state* s) {
    if (s->args->trail == TRAIL_NONE) return 1;
    const ga_document* doc = s->a.doc;
    s->trails = (plot_trail*)calloc(doc->node_count + 1u, sizeof(plot_trail));
    if (!s->trails) return 0;
    for (uint32_t i = 0; i < doc->node_count; i++) {
        if (!s->selected[i]) continue;
        plot_trail* t = &s->trails[s->trail_count++];
        t->node = (int32_t)i;
        t->node_b = partner_of(s, (int32_t)i);
        t->xyz = (double*)malloc(sizeof(double) * 3 * s->time_count);
        if (!t->xyz) return 0;
        if (s->has_b && t->node_b >= 0) {
            t->xyz_b = (double*)malloc(sizeof(double) * 3 * s->time_count);
            if (!t->xyz_b) return 0;
        }
    }
    return 1;
}

static void world_position(const plot_side* side, int32_t node, double* out) {
    const int32_t slot = node >= 0 ? ga_rig_node_slot(side->rig, (uint32_t)node) : -1;
    for (int c = 0; c < 3; c++) out[c] = slot >= 0 ? side->world[16 * (size_t)slot + 12 + (size_t)c] : NAN;
}

static void sample_everything(plot_state* s) {
    for (size_t i = 0; i < s->time_count; i++) {
        const float time = (float)s->times[i];
        ga_sample(s->a.clip, time, s->a.cursor, &s->a.pose);
        if (s->has_b) ga_sample(s->b.clip, time, s->b.cursor, &s->b.pose);
        for (size_t p = 0; p < s->panel_count; p++) {
            plot_panel* panel = &s->panels[p];
            read_values(s->args, &s->a, panel->node, panel->path, panel->components,
                        panel->values + i * panel->components);
            if (panel->other)
                read_values(s->args, &s->b, panel->node_b, panel->path, panel->components,
                            panel->other + i * panel->components);
        }
        if (s->trail_count) {
            ga_pose_world_f64(s->a.rig, &s->a.pose, s->a.world);
            if (s->has_b) ga_pose_world_f64(s->b.rig, &s->b.pose, s->b.world);
            for (size_t t = 0; t < s->trail_count; t++) {
                world_position(&s->a, s->trails[t].node, s->trails[t].xyz + 3 * i);
                if (s->trails[t].xyz_b) world_position(&s->b, s->trails[t].node_b, s->trails[t].xyz_b + 3 * i);
            }
        }
    }
    for (size_t p = 0; p < s->panel_count; p++) {
        plot_panel* panel = &s->panels[p];
        if (panel->path != GA_PATH_ROTATION || s->args->quaternion) continue;
        unwrap(panel->values, s->time_count, panel->components, NULL);
        if (panel->other) unwrap(panel->other, s->time_count, panel->components, panel->values);
    }
    /* trails: without --nodes, the MAX_TRAILS nodes whose paths are longest (the ones that move) */
    for (size_t t = 0; t < s->trail_count; t++) {
        const double* p = s->trails[t].xyz;
        for (size_t i = 1; i < s->time_count; i++) {
            const double dx = p[3 * i] - p[3 * i - 3], dy = p[3 * i + 1] - p[3 * i - 2],
                         dz = p[3 * i + 2] - p[3 * i - 1];
            s->trails[t].length += sqrt(dx * dx + dy * dy + dz * dz);
        }
    }
    if (!s->args->nodes && s->trail_count > MAX_TRAILS) {
        for (size_t i = 0; i < MAX_TRAILS; i++) { /* selection of the longest, keeping node order afterwards */
            size_t best = i;
            for (size_t j = i + 1; j < s->trail_count; j++)
                if (s->trails[j].length > s->trails[best].length) best = j;
            plot_trail swap = s->trails[i];
            s->trails[i] = s->trails[best];
            s->trails[best] = swap;
        }
        for (size_t j = MAX_TRAILS; j < s->trail_count; j++) {
            free(s->trails[j].xyz);
            free(s->trails[j].xyz_b);
            s->trails[j].xyz = s->trails[j].xyz_b = NULL;
        }
        s->trail_count = MAX_TRAILS;
        for (size_t i = 1; i < s->trail_count; i++) /* back to node order */
            for (size_t j = i; j > 0 && s->trails[j - 1].node > s->trails[j].node; j--) {
                plot_trail swap = s->trails[j];
                s->trails[j] = s->trails[j - 1];
                s->trails[j - 1] = swap;
            }
    }
}

/* ================================================================================================
 * Drawing
 * ============================================================================================== */

static const char* node_label(const ga_document* doc, int32_t node, char* buffer, size_t size) {
    if (node < 0) snprintf(buffer, size, "(none)");
    else if (doc->nodes[node].name.length) snprintf(buffer, size, "node %d '%s'", node, doc->nodes[node].name.data);
    else snprintf(buffer, size, "node %d (unnamed)", node);
    return buffer;
}

static const char* component_name(const plot_args* o, ga_path path, uint32_t c, char* buffer, size_t size) {
    static const char* const xyzw[] = {"x", "y", "z", "w"};
    if (path == GA_PATH_WEIGHTS) snprintf(buffer, size, "w%u", c);
    else if (path == GA_PATH_ROTATION && !o->quaternion) snprintf(buffer, size, "%s angle", xyzw[c]);
    else snprintf(buffer, size, "%s", xyzw[c]);
    return buffer;
}

static const char* unit_of(const plot_args* o, ga_path path) {
    switch (path) {
    case GA_PATH_TRANSLATION: return "translation (m)";
    case GA_PATH_ROTATION: return o->quaternion ? "rotation (quaternion)" : "rotation (deg, XYZ)";
    case GA_PATH_SCALE: return "scale (factor)";
    case GA_PATH_WEIGHTS: return "morph weight";
    default: return "";
    }
}

static const char* series_color(const svg_theme* theme, uint32_t c) { return theme->series[c % SVG_SERIES_COLORS]; }

/* The y window of a panel's values (both sides). */
static void value_range(const double* values, const double* other, size_t n, double* lo, double* hi) {
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(values[i])) *lo = fmin(*lo, values[i]), *hi = fmax(*hi, values[i]);
        if (other && isfinite(other[i])) *lo = fmin(*lo, other[i]), *hi = fmax(*hi, other[i]);
    }
    if (*lo > *hi) *lo = *hi = 0.0;
}

static double* column(const double* values, size_t count, uint32_t components, uint32_t c, double* out) {
    for (size_t i = 0; i < count; i++) out[i] = values[i * components + c];
    return out;
}

/* Where the keys of a track sit on the dense time axis (indices into s->times), and how many. */
static size_t key_indices(const plot_state* s, const ga_raw_track* track, size_t* out) {
    size_t n = 0;
    for (uint32_t k = 0; k < track->key_count; k++) {
        const double key = track->times[k];
        if (key < s->from || key > s->to) continue;
        size_t lo = 0, hi = s->time_count;
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (s->times[mid] < key) lo = mid + 1;
            else hi = mid;
        }
        if (lo < s->time_count && s->times[lo] == key) out[n++] = lo;
    }
    return n;
}

static void draw_time_frame(const svg_canvas* c, const plot_state* s, svg_frame* f, double lo, double hi,
                            const char* y_title, int last) {
    double y_step;
    f->y0 = lo;
    f->y1 = hi;
    svg_nice_window(&f->y0, &f->y1, (int)fmax(2.0, f->height / 40.0), &y_step);
    f->x0 = s->from;
    f->x1 = s->to;
    const double x_step = svg_nice_step(s->to - s->from, (int)fmax(2.0, f->width / 90.0));
    svg_grid(c, f, x_step, y_step);
    svg_axes(c, f, x_step, y_step, last ? "time (s)" : NULL, y_title);
}

/* A panel's title: node, channel, interpolation and keys; with --diff, the node's world error. */
static void draw_panel_title(const svg_canvas* c, const plot_state* s, const plot_panel* p, double x, double y) {
    const ga_raw_track* track = &s->a.raw->tracks[p->track];
    char node[160], title[320];
    snprintf(title, sizeof title, "%s - %s - %s, %u keys", node_label(s->a.doc, p->node, node, sizeof node),
             ga_path_name(p->path), ga_interpolation_name(track->interpolation), track->key_count);
    const svg_font bold = {13, NULL, NULL, 1, 0};
    svg_text(c, x, y, &bold, title);
    /* the component legend at the right */
    double right = c->width - MARGIN_RIGHT;
    for (uint32_t k = p->components; k-- > 0;) {
        char name[32];
        const svg_font font = {12, "end", series_color(c->theme, k), 1, 0};
        component_name(s->args, p->path, k, name, sizeof name);
        svg_text(c, right, y, &font, name);
        right -= 12.0 + 7.0 * (double)strlen(name);
    }
}

/* Under the frame, right-aligned: with --diff, the node's world error (or that it has no partner). */
static void draw_panel_note(const svg_canvas* c, const plot_state* s, const plot_panel* p, const svg_frame* f,
                            int last) {
    char line[200];
    if (p->diff)
        snprintf(line, sizeof line, "diff: position max %.3g m, rotation max %.3g deg (world, this node)",
                 p->diff->stats[GA_DIFF_POSITION].max, p->diff->stats[GA_DIFF_ROTATION].max);
    else if (s->has_b && p->node_b < 0) snprintf(line, sizeof line, "no partner node in the --diff file");
    else return;
    const svg_font muted = {11, "end", c->theme->muted, 0, 0};
    svg_text(c, f->left + f->width, f->top + f->height + (last ? 50 : 32), &muted, line); /* under "time (s)" */
}

static void draw_panel(const svg_canvas* c, const plot_state* s, const plot_panel* p, double top, double height,
                       int last, double* column_a, double* column_b, size_t* keys) {
    draw_panel_title(c, s, p, MARGIN_LEFT, top + 16);
    svg_frame f = {MARGIN_LEFT, top + PANEL_TITLE, c->width - MARGIN_LEFT - MARGIN_RIGHT, height, 0, 1, 0, 1};
    double lo, hi;
    value_range(p->values, p->other, s->time_count * p->components, &lo, &hi);
    draw_time_frame(c, s, &f, lo, hi, unit_of(s->args, p->path), last);
    draw_panel_note(c, s, p, &f, last);
    const ga_raw_track* track = &s->a.raw->tracks[p->track];
    const size_t key_count = key_indices(s, track, keys);
    for (uint32_t k = 0; k < p->components; k++) {
        const char* color = series_color(c->theme, k);
        column(p->values, s->time_count, p->components, k, column_a);
        if (p->other) {
            column(p->other, s->time_count, p->components, k, column_b);
            svg_band(c, &f, s->times, column_a, column_b, s->time_count, color, 0.25);
        }
        const svg_stroke line = {color, 1.8, NULL, 0, 1};
        svg_polyline(c, &f, s->times, column_a, s->time_count, &line);
        if (p->other) {
            const svg_stroke dashed = {color, 1.4, "5 3", 0.9, 0};
            svg_polyline(c, &f, s->times, column_b, s->time_count, &dashed);
        }
        double kx[64], ky[64];
        for (size_t i = 0; i < key_count;) { /* key markers in batches */
            size_t n = 0;
            for (; i < key_count && n < 64; i++, n++) {
                kx[n] = s->times[keys[i]];
                ky[n] = column_a[keys[i]];
            }
            svg_dots(c, &f, kx, ky, n, color, (double)key_count * 8.0 > f.width ? 1.6 : 2.6, c->theme->background);
        }
    }
}

/* --diff: the world-space position error over time, the largest over the matched nodes at each time
 * and the worst node's, with the threshold. From ga_diff's own samples (its times). */
static double draw_diff_panel(const svg_canvas* c, const plot_state* s, double top, double height) {
    const ga_diff_report* d = s->diff;
    char title[200], node[160];
    const ga_diff_stats* worst = &d->stats[GA_DIFF_POSITION];
    snprintf(title, sizeof title, "World position error (gltfanim diff: node origins and shell points at %g m)",
             d->shell);
    const svg_font bold = {13, NULL, NULL, 1, 0};
    svg_text(c, MARGIN_LEFT, top + 16, &bold, title);
    svg_frame f = {MARGIN_LEFT, top + PANEL_TITLE, c->width - MARGIN_LEFT - MARGIN_RIGHT, height, 0, 1, 0, 1};
    double* xs = (double*)malloc(sizeof(double) * (d->time_count + 1u));
    double* all = (double*)malloc(sizeof(double) * (d->time_count + 1u));
    double* one = (double*)malloc(sizeof(double) * (d->time_count + 1u));
    double* zero = (double*)calloc(d->time_count + 1u, sizeof(double));
    if (!xs || !all || !one || !zero) {
        free(xs), free(all), free(one), free(zero);
        return -1;
    }
    uint32_t worst_pair = 0;
    for (uint32_t i = 0; i < d->node_count; i++)
        if (d->nodes[i].node_a == worst->max_node) worst_pair = i;
    size_t n = 0;
    for (uint32_t t = 0; t < d->time_count; t++) {
        if ((double)d->times[t] < s->from || (double)d->times[t] > s->to) continue;
        double m = 0.0;
        for (uint32_t i = 0; i < d->node_count; i++) m = fmax(m, (double)ga_diff_error(d, i, t, GA_DIFF_POSITION));
        xs[n] = d->times[t];
        all[n] = m;
        one[n] = d->node_count ? (double)ga_diff_error(d, worst_pair, t, GA_DIFF_POSITION) : 0.0;
        n++;
    }
    double lo = 0.0, hi = d->threshold;
    for (size_t i = 0; i < n; i++) hi = fmax(hi, all[i]);
    draw_time_frame(c, s, &f, lo, hi, "error (m)", 0);
    const char* color = c->theme->series[0];
    svg_band(c, &f, xs, zero, all, n, color, 0.2);
    const svg_stroke line = {color, 1.8, NULL, 0, 1};
    svg_polyline(c, &f, xs, all, n, &line);
    const svg_stroke node_line = {c->theme->series[2], 1.4, "5 3", 0, 0};
    svg_polyline(c, &f, xs, one, n, &node_line);
    const svg_stroke threshold = {c->theme->muted, 1.0, "2 3", 0, 0};
    svg_line(c, f.left, svg_frame_y(&f, d->threshold), f.left + f.width, svg_frame_y(&f, d->threshold), &threshold);
    const svg_font legend = {11, "end", c->theme->muted, 0, 0};
    char text[512];
    snprintf(text, sizeof text,
             "max %.3g m at %.3g s, p99 %.3g m, %.2f %% within %g m; solid: max over %u nodes, dashed: %s, dotted: "
             "threshold",
             worst->max, (double)worst->max_time, worst->p99, 100.0 * d->under_threshold, d->threshold, d->node_count,
             node_label(s->a.doc, worst->max_node, node, sizeof node));
    svg_text(c, f.left + f.width, f.top + f.height + 32, &legend, text);
    free(xs), free(all), free(one), free(zero);
    return 0;
}

/* The trail view's plane: horizontal and vertical world components (vertical sign -1 for top). */
static void trail_axes(trail_view view, int* h, int* v, double* v_sign, const char** h_title, const char** v_title) {
    switch (view) {
    case TRAIL_TOP: *h = 0, *v = 2, *v_sign = -1.0, *h_title = "x (m)", *v_title = "-z (m)"; break;
    case TRAIL_FRONT: *h = 0, *v = 1, *v_sign = 1.0, *h_title = "x (m)", *v_title = "y (m), up"; break;
    default: *h = 2, *v = 1, *v_sign = 1.0, *h_title = "z (m), forward", *v_title = "y (m), up"; break;
    }
}

static const char* trail_view_name(trail_view view) {
    return view == TRAIL_TOP     ? "top view (from +y)"
           : view == TRAIL_FRONT ? "front view (from +z)"
                                 : "side view (from +x)";
}

static int draw_trails(const svg_canvas* c, const plot_state* s, double top, double height) {
    int h, v;
    double v_sign;
    const char *h_title, *v_title;
    trail_axes(s->args->trail, &h, &v, &v_sign, &h_title, &v_title);
    char title[200];
    snprintf(title, sizeof title, "World positions over %g-%g s, %s%s", s->from, s->to, trail_view_name(s->args->trail),
             s->has_b ? "; dashed: the --diff file" : "");
    const svg_font bold = {13, NULL, NULL, 1, 0};
    svg_text(c, MARGIN_LEFT, top + 16, &bold, title);
    const double legend_width = 220;
    svg_frame f = {
        MARGIN_LEFT, top + PANEL_TITLE + 4, c->width - MARGIN_LEFT - MARGIN_RIGHT - legend_width, height, 0, 1, 0, 1};
    double* xs = (double*)malloc(sizeof(double) * s->time_count);
    double* ys = (double*)malloc(sizeof(double) * s->time_count);
    if (!xs || !ys) {
        free(xs), free(ys);
        return -1;
    }
    double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_lo = HUGE_VAL, y_hi = -HUGE_VAL;
    for (size_t t = 0; t < s->trail_count; t++)
        for (int side = 0; side < 2; side++) {
            const double* p = side ? s->trails[t].xyz_b : s->trails[t].xyz;
            for (size_t i = 0; p && i < s->time_count; i++) {
                if (!isfinite(p[3 * i + (size_t)h]) || !isfinite(p[3 * i + (size_t)v])) continue;
                x_lo = fmin(x_lo, p[3 * i + (size_t)h]), x_hi = fmax(x_hi, p[3 * i + (size_t)h]);
                y_lo = fmin(y_lo, v_sign * p[3 * i + (size_t)v]), y_hi = fmax(y_hi, v_sign * p[3 * i + (size_t)v]);
            }
        }
    if (x_lo > x_hi) x_lo = x_hi = y_lo = y_hi = 0.0;
    /* one nice step for both axes, then one scale; a node that hardly moves gets a window of at least
     * 1e-3 of its distance from the origin (1 mm at the origin), so float noise stays a dot */
    const double magnitude = fmax(fmax(fabs(x_lo), fabs(x_hi)), fmax(fabs(y_lo), fabs(y_hi)));
    const double span = fmax(fmax(x_hi - x_lo, y_hi - y_lo), fmax(1e-3 * magnitude, 1e-3));
    double step = svg_nice_step(span > 0 ? span : 1.0, 8);
    const double x_mid = 0.5 * (x_lo + x_hi), y_mid = 0.5 * (y_lo + y_hi);
    x_lo = fmin(x_lo, x_mid - 0.5 * span), x_hi = fmax(x_hi, x_mid + 0.5 * span);
    y_lo = fmin(y_lo, y_mid - 0.5 * span), y_hi = fmax(y_hi, y_mid + 0.5 * span);
    f.x0 = floor((x_lo - 0.05 * span) / step) * step;
    f.x1 = ceil((x_hi + 0.05 * span) / step) * step;
    f.y0 = floor((y_lo - 0.05 * span) / step) * step;
    f.y1 = ceil((y_hi + 0.05 * span) / step) * step;
    if (f.x1 <= f.x0) f.x0 -= step, f.x1 += step;
    if (f.y1 <= f.y0) f.y0 -= step, f.y1 += step;
    svg_frame_fit_area(&f);
    svg_grid(c, &f, step, step);
    svg_axes(c, &f, step, step, h_title, v_title);
    double legend_y = top + PANEL_TITLE + 20;
    for (size_t t = 0; t < s->trail_count; t++) {
        const plot_trail* trail = &s->trails[t];
        const char* color = series_color(c->theme, (uint32_t)t);
        for (int side = 0; side < 2; side++) {
            const double* p = side ? trail->xyz_b : trail->xyz;
            if (!p) continue;
            for (size_t i = 0; i < s->time_count; i++) {
                xs[i] = p[3 * i + (size_t)h];
                ys[i] = v_sign * p[3 * i + (size_t)v];
            }
            const svg_stroke line = {color, side ? 1.4 : 2.0, side ? "5 3" : NULL, 0, 1};
            svg_polyline(c, &f, xs, ys, s->time_count, &line);
            if (side) continue;
            double dx[11], dy[11]; /* dots at tenths of the window */
            size_t n = 0;
            for (int k = 0; k <= 10; k++) {
                const double when = s->from + (s->to - s->from) * k / 10.0;
                size_t i = 0;
                while (i + 1 < s->time_count && s->times[i] < when) i++;
                dx[n] = xs[i];
                dy[n] = ys[i];
                n++;
            }
            svg_dots(c, &f, dx, dy, n, color, 2.6, NULL);
            if (t == 0) {
                char label[64];
                const svg_font small = {11, NULL, NULL, 0, 0};
                snprintf(label, sizeof label, "t = %g s", s->from);
                svg_text(c, svg_frame_x(&f, xs[0]) + 8, svg_frame_y(&f, ys[0]) + 4, &small, label);
                snprintf(label, sizeof label, "t = %g s", s->to);
                const double gap = hypot(svg_frame_x(&f, xs[s->time_count - 1]) - svg_frame_x(&f, xs[0]),
                                         svg_frame_y(&f, ys[s->time_count - 1]) - svg_frame_y(&f, ys[0]));
                if (gap > 14.0)
                    svg_text(c, svg_frame_x(&f, xs[s->time_count - 1]) + 8, svg_frame_y(&f, ys[s->time_count - 1]) + 4,
                             &small, label);
            }
        }
        char name[160], detail[64];
        node_label(s->a.doc, trail->node, name, sizeof name);
        snprintf(detail, sizeof detail, "path %.3g m", trail->length);
        const svg_stroke sample = {color, 3, NULL, 0, 0};
        legend_y += svg_legend_entry(c, c->width - MARGIN_RIGHT - legend_width + 24, legend_y, &sample, name, detail);
    }
    const svg_font muted = {11, NULL, c->theme->muted, 0, 0};
    svg_text(c, c->width - MARGIN_RIGHT - legend_width + 24, legend_y, &muted, "dots every tenth of the window");
    free(xs), free(ys);
    return 0;
}

static double trail_height(const plot_state* s, double width) {
    if (s->args->trail == TRAIL_NONE) return 0.0;
    const double h = width - MARGIN_LEFT - MARGIN_RIGHT - 220;
    return fmin(fmax(h * 0.6, 200.0), 520.0);
}

static int draw(FILE* out, const plot_state* s) {
    const plot_args* o = s->args;
    const double width = o->width ? (double)o->width : DEFAULT_WIDTH;
    const double trail = trail_height(s, width);
    const double block = PANEL_TITLE + PANEL_BOTTOM;
    const size_t panels = s->panel_count + (s->diff ? 1u : 0u);
    const double fixed = HEADER_HEIGHT + (trail > 0 ? trail + block : 0.0) + (s->panels_left_out ? 24.0 : 0.0) +
                         (s->has_b ? 18.0 : 0.0); /* the last panel's diff note */
    double panel_height = PANEL_DEFAULT_HEIGHT, height;
    if (o->height) {
        height = (double)o->height;
        panel_height = panels ? (height - fixed) / (double)panels - block : 0.0;
        if (panels && panel_height < PANEL_MIN_HEIGHT) {
            fprintf(stderr,
                    "gltfanim %s: --size: %llu px is too short for %zu panels (each needs %d px); choose fewer with "
                    "--nodes or --channels, or give a larger H (or 0)\n",
                    verb, o->height, panels, PANEL_MIN_HEIGHT + (int)block);
            return CLI_USAGE;
        }
    } else {
        height = fixed + (double)panels * (panel_height + block);
    }
    const svg_theme* theme = o->theme ? o->theme : svg_theme_light();
    const ga_document* doc = s->a.doc;
    char title[512], animation[200];
    const ga_string name = doc->animations[s->a.animation].name;
    snprintf(animation, sizeof animation, "animation %d%s%s%s", s->a.animation, name.length ? " '" : "",
             name.length ? name.data : "", name.length ? "'" : "");
    snprintf(title, sizeof title, "%s: %s", o->path, animation);
    svg_canvas c;
    svg_begin(&c, out, theme, width, height, title);
    const svg_font heading = {16, NULL, NULL, 1, 0};
    svg_text(&c, 24, 30, &heading, title);
    char subtitle[600];
    snprintf(subtitle, sizeof subtitle,
             "%zu channels over %g-%g s (clip %g s), %zu samples: runtime curves, dots at keys%s", s->panel_count,
             s->from, s->to, (double)ga_clip_duration(s->a.clip), s->time_count,
             o->quaternion ? "" : "; rotations as Euler angles XYZ (R = Rx Ry Rz)");
    const svg_font muted = {12, NULL, theme->muted, 0, 0};
    svg_text(&c, 24, 50, &muted, subtitle);
    if (s->has_b) {
        char line[600];
        const char* slash = strrchr(o->diff_path, '/');
        snprintf(line, sizeof line, "dashed: %s, animation %d (--diff); filled: the band between the two curves",
                 slash ? slash + 1 : o->diff_path, s->b.animation);
        svg_text(&c, 24, 66, &muted, line);
    }
    double top = HEADER_HEIGHT;
    double* column_a = (double*)malloc(sizeof(double) * (s->time_count + 1u));
    double* column_b = (double*)malloc(sizeof(double) * (s->time_count + 1u));
    size_t* keys = (size_t*)malloc(sizeof(size_t) * (s->time_count + 1u));
    int failed = !column_a || !column_b || !keys;
    if (!failed && trail > 0) {
        failed = draw_trails(&c, s, top, trail) != 0;
        top += trail + block;
    }
    if (!failed && s->diff) {
        failed = draw_diff_panel(&c, s, top, panel_height) != 0;
        top += panel_height + block;
    }
    for (size_t p = 0; !failed && p < s->panel_count; p++) {
        draw_panel(&c, s, &s->panels[p], top, panel_height, p + 1 == s->panel_count, column_a, column_b, keys);
        top += panel_height + block;
    }
    if (s->panels_left_out) {
        char note[200];
        snprintf(note, sizeof note,
                 "%zu more channels are not drawn (--max-panels %llu): choose with --nodes or --channels",
                 s->panels_left_out, o->max_panels);
        svg_text(&c, 24, top + 12, &muted, note);
    }
    svg_end(&c);
    free(column_a), free(column_b), free(keys);
    if (failed) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    return CLI_OK;
}

/* ================================================================================================
 * The command
 * ============================================================================================== */

static void free_state(plot_state* s) {
    for (size_t p = 0; s->panels && p < s->panel_count + s->panels_left_out; p++) {
        free(s->panels[p].values);
        free(s->panels[p].other);
    }
    free(s->panels);
    for (size_t t = 0; s->trails && t < s->trail_count; t++) {
        free(s->trails[t].xyz);
        free(s->trails[t].xyz_b);
    }
    free(s->trails);
    free(s->times);
    free(s->selected);
    ga_diff_report_free(s->diff);
    close_side(&s->a);
    if (s->has_b) close_side(&s->b);
}

static int prepare(plot_state* s) {
    const plot_args* o = s->args;
    int code = open_side(o, o->path, o->animation, &s->a);
    if (code != CLI_OK) return code;
    if (o->diff_path) {
        s->has_b = 1;
        code = open_side(o, o->diff_path, o->diff_animation ? o->diff_animation : o->animation, &s->b);
        if (code != CLI_OK) return code;
    }
    s->selected = (uint8_t*)malloc(s->a.doc->node_count + 1u);
    if (!s->selected) return CLI_INVALID_INPUT;
    code = select_nodes(o, s->a.doc, s->selected);
    if (code != CLI_OK) return code;
    const double duration = ga_clip_duration(s->a.clip);
    s->from = o->from;
    s->to = o->to >= 0.0 ? o->to : (duration > s->from ? duration : s->from + 1.0);
    if (s->has_b) {
        unsigned printed = 0;
        ga_diff_options options;
        memset(&options, 0, sizeof options);
        options.match = o->match;
        options.diagnostic = note_diagnostic;
        options.diagnostic_user = &printed;
        const ga_result result = ga_diff(s->a.doc, s->a.animation, s->b.doc, s->b.animation, &options, &s->diff);
        if (result != GA_SUCCESS) {
            if (!printed) fprintf(stderr, "gltfanim %s: cannot compare: %s\n", verb, ga_result_string(result));
            return CLI_INVALID_INPUT;
        }
    }
    const int times = plan_times(s);
    if (times <= 0) return times < 0 ? CLI_INVALID_INPUT : (fprintf(stderr, "gltfanim %s: out of memory\n", verb), 1);
    const int panels = plan_panels(s);
    if (panels <= 0) return panels < 0 ? CLI_INVALID_INPUT : (fprintf(stderr, "gltfanim %s: out of memory\n", verb), 1);
    if (!plan_trails(s)) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    if (s->panel_count == 0 && s->trail_count == 0 && !s->diff) {
        fprintf(stderr, "gltfanim %s: no channel of animation %d on the chosen nodes and channels\n", verb,
                s->a.animation);
        return CLI_INVALID_INPUT;
    }
    if (s->panels_left_out && !o->quiet)
        fprintf(stderr, "note: %zu of %zu channels drawn (--max-panels %llu); choose with --nodes or --channels\n",
                s->panel_count, s->panel_count + s->panels_left_out, o->max_panels);
    sample_everything(s);
    return CLI_OK;
}

int cli_plot(int argc, char** argv) {
    plot_args o;
    memset(&o, 0, sizeof o);
    o.to = -1.0;
    o.samples = DEFAULT_SAMPLES;
    o.max_panels = DEFAULT_MAX_PANELS;
    int code = parse_arguments(argc, argv, &o);
    if (code >= 0) return code;
    plot_state s;
    memset(&s, 0, sizeof s);
    s.args = &o;
    code = prepare(&s);
    if (code == CLI_OK) {
        char* text = NULL;
        size_t size = 0;
        FILE* memory = open_memstream(&text, &size);
        if (!memory) {
            fprintf(stderr, "gltfanim %s: out of memory\n", verb);
            code = CLI_INVALID_INPUT;
        } else {
            code = draw(memory, &s);
            if (ferror(memory)) code = CLI_INVALID_INPUT;
            if (fclose(memory) != 0 && code == CLI_OK) code = CLI_INVALID_INPUT;
        }
        if (code == CLI_OK && o.output) {
            const ga_result result = ga_write_file_atomic(o.output, text, size);
            if (result != GA_SUCCESS) {
                fprintf(stderr, "gltfanim %s: cannot write %s: %s\n", verb, o.output, ga_result_string(result));
                code = CLI_INVALID_INPUT;
            }
        } else if (code == CLI_OK && fwrite(text, 1, size, stdout) != size) {
            code = CLI_INVALID_INPUT;
        }
        free(text);
    }
    free_state(&s);
    return code;
}
