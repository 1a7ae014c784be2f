/* gltfanim demo: a sci-fi cargo ship takes off and hovers. Builds the asset (two clips, Takeoff and
 * Hover) with the library's writer, loads it back, plays it on the mixer (Takeoff, then a cross-fade
 * to Hover), prints the thruster nozzles' world-space motion and draws their arcs as an SVG side view.
 * See docs/DEMO.md. */
#include "cli.h"
#include "svg_plot.h"

#include <getopt.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { NOZZLE_COUNT = 4, ARC_SAMPLES = 241, MAX_LIFT_KEYS = 2 };

#define DEMO_DURATION 4.0f     /* seconds of takeoff */
#define DEMO_FADE_START 3.0f   /* the mixer cross-fades from Takeoff to Hover ... */
#define DEMO_FADE 1.0f         /* ... over this many seconds */
#define DEMO_TOTAL 6.0f        /* seconds shown */
#define DEMO_HOVER_PERIOD 2.0f /* the Hover clip: the ship bobs up and back down */
#define DEMO_HOVER_BOB 0.6f    /* metres above DEMO_LIFT at mid-period */
#define DEMO_HOVER_TILT 10.0f  /* degrees every nozzle holds while hovering */
#define DEMO_LIFT 10.0f        /* metres the ship rises */
#define DEMO_TILT 45.0f        /* degrees each nozzle tilts about X */
#define DEMO_TIP_LENGTH 1.5f   /* exhaust tip below the nozzle pivot, metres */
#define DEMO_TABLE_STEP 0.25f  /* seconds between table rows */
#define DEMO_PI 3.14159265358979323846

/* One thruster nozzle: a pivot node on Thruster_Parent with an exhaust tip child. */
typedef struct nozzle_spec {
    const char* label; /* "Front" */
    float mount[3];    /* pivot translation in Thruster_Parent space */
    ga_interpolation interpolation;
    ga_component_type storage; /* output accessor component type */
    uint32_t key_count;
    float times[4];
    float degrees[4];  /* tilt at each key */
    const char* color; /* SVG stroke */
} nozzle_spec;

static const nozzle_spec NOZZLES[NOZZLE_COUNT] = {
    {"Front",
     {0.0f, -1.0f, 4.0f},
     GA_INTERPOLATION_LINEAR,
     GA_COMPONENT_FLOAT,
     2,
     {0.0f, 4.0f},
     {0.0f, 45.0f},
     "#d62728"},
    {"Back",
     {0.0f, -1.0f, -4.0f},
     GA_INTERPOLATION_CUBICSPLINE,
     GA_COMPONENT_FLOAT,
     2,
     {0.0f, 4.0f},
     {0.0f, 45.0f},
     "#1f77b4"},
    {"Left",
     {-2.5f, -1.0f, 1.2f},
     GA_INTERPOLATION_STEP,
     GA_COMPONENT_FLOAT,
     4,
     {0.0f, 1.0f, 2.0f, 3.0f},
     {0.0f, 15.0f, 30.0f, 45.0f},
     "#2ca02c"},
    {"Right",
     {2.5f, -1.0f, -1.2f},
     GA_INTERPOLATION_LINEAR,
     GA_COMPONENT_SHORT,
     3,
     {0.0f, 2.0f, 4.0f},
     {0.0f, 22.5f, 45.0f},
     "#9467bd"},
};

/* Where one nozzle is at one time. */
typedef struct nozzle_state {
    float tip[3]; /* exhaust tip, world space */
    float tilt;   /* degrees about X, world space */
} nozzle_state;

/* The loaded asset and what sampling it needs. */
typedef struct ship_run {
    ga_document* document;
    ga_rig* rig;
    ga_clip* clip;
    ga_clip* hover;
    ga_mixer* mixer;
    uint32_t takeoff_action, hover_action;
    double weights[2]; /* effective weights of Takeoff and Hover at the last sample */
    void* pose_memory;
    ga_pose pose;
    float* world;     /* 16 floats per rig slot */
    uint32_t* cursor; /* one per clip track */
    uint32_t parent_slot;
    uint32_t nozzle_slots[NOZZLE_COUNT], tip_slots[NOZZLE_COUNT];
} ship_run;

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static void print_help(void) {
    fputs("Usage: gltfanim demo [--out DIR]\n"
          "\n"
          "Builds a sci-fi cargo ship with the gltfanim writer: Cargo_Ship > Thruster_Parent (lifts off\n"
          "10 m in 4 s, CUBICSPLINE) > four Thruster_Nozzle_* pivots (tilt 45 degrees about X with STEP,\n"
          "LINEAR and CUBICSPLINE rotations, one stored as normalized int16), each with an exhaust tip.\n"
          "Writes DIR/cargo_ship.glb, loads it back, samples the takeoff every 0.25 s, prints each\n"
          "nozzle's exhaust tip world position and tilt, and writes DIR/cargo_ship_arcs.svg, a side view\n"
          "(z/y plane) of the tips' world-space arcs. Both files are written atomically.\n"
          "\n"
          "Options:\n"
          "  --out DIR     folder for the files (default: the current folder; it must exist)\n"
          "  -h, --help    show this help and exit\n"
          "\n"
          "Exit status: 0 success, 1 a file could not be written or read back, 2 usage error.\n",
          stdout);
}

/* Returns CLI_OK with *out_dir set, CLI_USAGE, or -1 after printing the help. Parsed with the
 * getopt_long helpers every verb uses (tools/cli_common.c). */
static int parse_arguments(int argc, char** argv, const char** out_dir) {
    static const struct option long_options[] = {
        {"out", required_argument, NULL, 'd'}, {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
    *out_dir = ".";
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":h", long_options, &first)) != -1) {
        if (c == 'h') {
            print_help();
            return -1;
        }
        if (c != 'd') return cli_getopt_error("demo", c, argv);
        *out_dir = cli_optarg();
        if (!**out_dir) return cli_usage("demo", "--out needs a folder, got ''");
    }
    if (cli_optind() < argc) return cli_usage("demo", "unexpected argument '%s'", argv[cli_optind()]);
    return CLI_OK;
}

/* DIR/NAME, malloc'ed; NULL when out of memory. */
static char* join_path(const char* dir, const char* name) {
    size_t dir_length = strlen(dir), name_length = strlen(name);
    int needs_slash = dir_length > 0 && dir[dir_length - 1] != '/';
    char* path = (char*)malloc(dir_length + (size_t)needs_slash + name_length + 1);
    if (!path) return NULL;
    memcpy(path, dir, dir_length);
    if (needs_slash) path[dir_length] = '/';
    memcpy(path + dir_length + (size_t)needs_slash, name, name_length + 1);
    return path;
}

static int fail(const char* what, const char* path, ga_result result) {
    fprintf(stderr, "error: demo: %s %s: %s\n", what, path, ga_result_string(result));
    return CLI_INVALID_INPUT;
}

/* ================================================================================================
 * Building the ship with the writer
 * ============================================================================================== */

static void tilt_quaternion(float degrees, float out[4]) {
    double half = degrees * DEMO_PI / 360.0;
    out[0] = (float)sin(half);
    out[1] = 0.0f;
    out[2] = 0.0f;
    out[3] = (float)cos(half);
}

/* Thruster_Parent rises 0 -> DEMO_LIFT; zero tangents make the cubic ease in and out. */
static ga_result add_lift_channel(ga_writer* writer, uint32_t animation, uint32_t parent) {
    const float times[MAX_LIFT_KEYS] = {0.0f, DEMO_DURATION};
    const float values[MAX_LIFT_KEYS * 9] = {
        0, 0, 0, 0, 0,         0, 0, 0, 0, /* key 0: in-tangent, value, out-tangent */
        0, 0, 0, 0, DEMO_LIFT, 0, 0, 0, 0, /* key 1 */
    };
    ga_writer_channel channel = {parent, GA_PATH_TRANSLATION, GA_INTERPOLATION_CUBICSPLINE, times, MAX_LIFT_KEYS,
                                 values, GA_COMPONENT_FLOAT};
    return ga_writer_add_channel(writer, animation, &channel, NULL);
}

/* The nozzle's rotation keys (with zero tangents for CUBICSPLINE). */
static ga_result add_tilt_channel(ga_writer* writer, uint32_t animation, uint32_t node, const nozzle_spec* spec) {
    float values[4 * 3 * 4];
    int cubic = spec->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    size_t stride = cubic ? 12 : 4;
    memset(values, 0, sizeof values);
    for (uint32_t k = 0; k < spec->key_count; ++k) {
        tilt_quaternion(spec->degrees[k], values + k * stride + (cubic ? 4 : 0)); /* the value, after in-tangent */
    }
    ga_writer_channel channel = {node,   GA_PATH_ROTATION, spec->interpolation, spec->times, spec->key_count,
                                 values, spec->storage};
    return ga_writer_add_channel(writer, animation, &channel, NULL);
}

/* Thruster_Nozzle_<label> on `parent`, with its exhaust tip child; returns the pivot node. */
static ga_result add_nozzle(ga_writer* writer, uint32_t parent, const nozzle_spec* spec, uint32_t* out_node) {
    char name[64], tip_name[80];
    const float tip[3] = {0.0f, -DEMO_TIP_LENGTH, 0.0f};
    uint32_t tip_node;
    snprintf(name, sizeof name, "Thruster_Nozzle_%s", spec->label);
    snprintf(tip_name, sizeof tip_name, "%s_Exhaust", name);
    ga_result result = ga_writer_add_node(writer, name, spec->mount, NULL, NULL, out_node);
    if (result == GA_SUCCESS) result = ga_writer_add_node(writer, tip_name, tip, NULL, NULL, &tip_node);
    if (result == GA_SUCCESS) result = ga_writer_add_child(writer, parent, *out_node);
    if (result == GA_SUCCESS) result = ga_writer_add_child(writer, *out_node, tip_node);
    return result;
}

/* Hover: Thruster_Parent bobs DEMO_LIFT -> +DEMO_HOVER_BOB -> DEMO_LIFT; every nozzle holds
 * DEMO_HOVER_TILT. LINEAR keys; the clip loops. */
static ga_result add_hover(ga_writer* writer, uint32_t parent, const uint32_t nozzles[NOZZLE_COUNT]) {
    uint32_t animation;
    const float times[3] = {0.0f, 0.5f * DEMO_HOVER_PERIOD, DEMO_HOVER_PERIOD};
    const float bob[9] = {0, DEMO_LIFT, 0, 0, DEMO_LIFT + DEMO_HOVER_BOB, 0, 0, DEMO_LIFT, 0};
    ga_result result = ga_writer_add_animation(writer, "Hover", &animation);
    ga_writer_channel lift = {parent, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, times, 3, bob, GA_COMPONENT_FLOAT};
    if (result == GA_SUCCESS) result = ga_writer_add_channel(writer, animation, &lift, NULL);
    float hold[8];
    tilt_quaternion(DEMO_HOVER_TILT, hold);
    memcpy(hold + 4, hold, 4 * sizeof(float));
    const float ends[2] = {0.0f, DEMO_HOVER_PERIOD};
    for (uint32_t i = 0; i < NOZZLE_COUNT && result == GA_SUCCESS; ++i) {
        ga_writer_channel tilt = {nozzles[i], GA_PATH_ROTATION,  GA_INTERPOLATION_LINEAR, ends, 2,
                                  hold,       GA_COMPONENT_FLOAT};
        result = ga_writer_add_channel(writer, animation, &tilt, NULL);
    }
    return result;
}

static ga_result build_ship(ga_writer* writer) {
    uint32_t ship, parent, animation, nozzle, nozzles[NOZZLE_COUNT];
    ga_result result = ga_writer_add_node(writer, "Cargo_Ship", NULL, NULL, NULL, &ship);
    if (result == GA_SUCCESS) result = ga_writer_add_node(writer, "Thruster_Parent", NULL, NULL, NULL, &parent);
    if (result == GA_SUCCESS) result = ga_writer_add_child(writer, ship, parent);
    if (result == GA_SUCCESS) result = ga_writer_add_scene(writer, "Hangar", &ship, 1, NULL);
    if (result == GA_SUCCESS) result = ga_writer_add_animation(writer, "Takeoff", &animation);
    if (result == GA_SUCCESS) result = add_lift_channel(writer, animation, parent);
    for (uint32_t i = 0; i < NOZZLE_COUNT && result == GA_SUCCESS; ++i) {
        result = add_nozzle(writer, parent, &NOZZLES[i], &nozzle);
        nozzles[i] = nozzle;
        if (result == GA_SUCCESS) result = add_tilt_channel(writer, animation, nozzle, &NOZZLES[i]);
    }
    if (result == GA_SUCCESS) result = add_hover(writer, parent, nozzles);
    return result;
}

static ga_result write_ship(const char* path) {
    ga_writer* writer = NULL;
    ga_result result = ga_writer_create(NULL, &writer);
    if (result == GA_SUCCESS) result = build_ship(writer);
    if (result == GA_SUCCESS) result = ga_writer_write_glb(writer, path);
    ga_writer_free(writer);
    return result;
}

/* ================================================================================================
 * Loading it back and sampling
 * ============================================================================================== */

static void close_run(ship_run* run) {
    free(run->cursor);
    free(run->world);
    free(run->pose_memory);
    ga_mixer_free(run->mixer);
    ga_clip_free(run->hover);
    ga_clip_free(run->clip);
    ga_rig_free(run->rig);
    ga_document_free(run->document);
    memset(run, 0, sizeof *run);
}

/* Rig slot of the node called `name`; false when there is none. */
static int find_slot(const ship_run* run, const char* name, uint32_t* out_slot) {
    for (uint32_t i = 0; i < run->document->node_count; ++i) {
        const char* node_name = run->document->nodes[i].name.data;
        if (!node_name || strcmp(node_name, name) != 0) continue;
        int32_t slot = ga_rig_node_slot(run->rig, i);
        if (slot < 0) return 0;
        *out_slot = (uint32_t)slot;
        return 1;
    }
    return 0;
}

static ga_result find_slots(ship_run* run) {
    char name[64], tip_name[80];
    if (!find_slot(run, "Thruster_Parent", &run->parent_slot)) return GA_ERROR_INVALID_GLTF;
    for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
        snprintf(name, sizeof name, "Thruster_Nozzle_%s", NOZZLES[i].label);
        snprintf(tip_name, sizeof tip_name, "%s_Exhaust", name);
        if (!find_slot(run, name, &run->nozzle_slots[i])) return GA_ERROR_INVALID_GLTF;
        if (!find_slot(run, tip_name, &run->tip_slots[i])) return GA_ERROR_INVALID_GLTF;
    }
    return GA_SUCCESS;
}

static ga_result allocate_pose(ship_run* run) {
    size_t bytes = (ga_pose_bytes(run->rig) + 15) & ~(size_t)15;
    uint32_t slots = ga_rig_node_count(run->rig);
    run->pose_memory = aligned_alloc(16, bytes ? bytes : 16);
    run->world = (float*)malloc(sizeof(float) * 16 * (slots ? slots : 1));
    run->cursor = (uint32_t*)calloc(ga_clip_track_count(run->clip) + 1, sizeof(uint32_t));
    if (!run->pose_memory || !run->world || !run->cursor) return GA_ERROR_OUT_OF_MEMORY;
    return ga_pose_init(run->rig, run->pose_memory, bytes, &run->pose);
}

static ga_result open_run(const char* path, ship_run* run) {
    memset(run, 0, sizeof *run);
    ga_result result = ga_load_file(NULL, path, &run->document);
    if (result == GA_SUCCESS && run->document->animation_count != 2) result = GA_ERROR_INVALID_GLTF;
    if (result == GA_SUCCESS) result = ga_rig_create(run->document, NULL, &run->rig);
    if (result == GA_SUCCESS) result = ga_clip_create(run->document, run->rig, 0, NULL, &run->clip);
    if (result == GA_SUCCESS) result = ga_clip_create(run->document, run->rig, 1, NULL, &run->hover);
    if (result == GA_SUCCESS) result = ga_mixer_create(run->rig, NULL, &run->mixer);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = run->clip;
    if (result == GA_SUCCESS) result = ga_mixer_add_action(run->mixer, &desc, &run->takeoff_action);
    desc.clip = run->hover;
    if (result == GA_SUCCESS) result = ga_mixer_add_action(run->mixer, &desc, &run->hover_action);
    if (result == GA_SUCCESS) {
        ga_action_set_loop(run->mixer, run->takeoff_action, GA_LOOP_ONCE, GA_REPEAT_FOREVER);
        ga_action_set_clamp_when_finished(run->mixer, run->takeoff_action, 1);
    }
    if (result == GA_SUCCESS) result = find_slots(run);
    if (result == GA_SUCCESS) result = allocate_pose(run);
    if (result != GA_SUCCESS) close_run(run);
    return result;
}

/* The mixer's pose at `time`: Takeoff plays (once, held at its end); at DEMO_FADE_START Hover (weight 1)
 * cross-fades in over DEMO_FADE, as three.js's crossFadeTo. The mixer is replayed from 0 (stop + play)
 * so any time can be asked for. */
static const ga_pose* mix_ship(ship_run* run, float time) {
    ga_mixer* m = run->mixer;
    ga_action_stop(m, run->takeoff_action);
    ga_action_stop(m, run->hover_action);
    ga_action_set_weight(m, run->takeoff_action, 1.0);
    ga_action_set_weight(m, run->hover_action, 0.0);
    ga_action_play(m, run->takeoff_action);
    ga_action_play(m, run->hover_action);
    const double start = ga_mixer_time(m); /* the mixer's clock keeps running between replays */
    if (time <= DEMO_FADE_START) {
        ga_mixer_update(m, time);
    } else {
        ga_mixer_update(m, DEMO_FADE_START);
        ga_action_set_weight(m, run->hover_action, 1.0);
        ga_action_cross_fade(m, run->takeoff_action, run->hover_action, DEMO_FADE, 0);
        ga_mixer_update(m, (double)time - (ga_mixer_time(m) - start));
    }
    run->weights[0] = ga_action_effective_weight(m, run->takeoff_action);
    run->weights[1] = ga_action_effective_weight(m, run->hover_action);
    return ga_mixer_pose(m);
}

/* The ship at `time`: its height and every nozzle's tip and tilt. */
static void sample_ship(ship_run* run, float time, float* ship_height, nozzle_state states[NOZZLE_COUNT]) {
    ga_pose_world(run->rig, mix_ship(run, time), run->world);
    *ship_height = run->world[16 * run->parent_slot + 13];
    for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
        const float* pivot = run->world + 16 * run->nozzle_slots[i];
        const float* tip = run->world + 16 * run->tip_slots[i];
        memcpy(states[i].tip, tip + 12, sizeof states[i].tip);
        /* The pivot's local Y axis is column 1; a tilt t about X maps Y to (0, cos t, sin t). */
        states[i].tilt = (float)(atan2(pivot[6], pivot[5]) * 180.0 / DEMO_PI);
    }
}

/* ================================================================================================
 * The table
 * ============================================================================================== */

static const char* storage_name(ga_component_type type) {
    return type == GA_COMPONENT_SHORT ? "int16 normalized" : type == GA_COMPONENT_BYTE ? "int8 normalized" : "float";
}

static void print_legend(void) {
    printf("Cargo_Ship > Thruster_Parent: translation CUBICSPLINE, 0 -> %.0f m up in %.0f s (ease in/out)\n",
           (double)DEMO_LIFT, (double)DEMO_DURATION);
    printf("Thruster_Parent > 4 nozzle pivots, each tilting %.0f deg about X; exhaust tip %.1f m below:\n",
           (double)DEMO_TILT, (double)DEMO_TIP_LENGTH);
    for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
        const nozzle_spec* n = &NOZZLES[i];
        char name[64];
        snprintf(name, sizeof name, "Thruster_Nozzle_%s", n->label);
        printf("  %-22s mount (%5.2f, %5.2f, %5.2f)  rotation %-11s %u keys, %s\n", name, (double)n->mount[0],
               (double)n->mount[1], (double)n->mount[2], ga_interpolation_name(n->interpolation), n->key_count,
               storage_name(n->storage));
    }
    printf("Hover (loops every %.0f s): the ship bobs %.1f m above %.0f m, every nozzle holds %.0f deg (LINEAR).\n",
           (double)DEMO_HOVER_PERIOD, (double)DEMO_HOVER_BOB, (double)DEMO_LIFT, (double)DEMO_HOVER_TILT);
    printf("Mixer: Takeoff (once, held at its end); at %.0f s cross-fade to Hover over %.0f s.\n",
           (double)DEMO_FADE_START, (double)DEMO_FADE);
}

static void print_table_header(void) {
    printf("\nExhaust tip world position (m; x stays at the mount x) and tilt (deg), every %.2f s:\n\n",
           (double)DEMO_TABLE_STEP);
    printf("%6s %11s %7s", "", "weights", "ship");
    for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
        char label[32];
        snprintf(label, sizeof label, "%s (%s%s)", NOZZLES[i].label, ga_interpolation_name(NOZZLES[i].interpolation),
                 NOZZLES[i].storage == GA_COMPONENT_SHORT ? " i16" : "");
        printf(i + 1 < NOZZLE_COUNT ? "  %-19s" : "  %s", label);
    }
    printf("\n%6s %5s %5s %7s", "t (s)", "take", "hover", "y");
    for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) printf("  %6s %6s %5s", "y", "z", "tilt");
    printf("\n%.*s\n", 26 + NOZZLE_COUNT * 21,
           "--------------------------------------------------------------"
           "------------------------------------------------------------");
}

static void print_table(ship_run* run) {
    int rows = (int)lroundf(DEMO_TOTAL / DEMO_TABLE_STEP);
    print_legend();
    print_table_header();
    for (int row = 0; row <= rows; ++row) {
        float time = (float)row * DEMO_TABLE_STEP, height;
        nozzle_state states[NOZZLE_COUNT];
        sample_ship(run, time, &height, states);
        printf("%6.2f %5.2f %5.2f %7.3f", (double)time, run->weights[0], run->weights[1], (double)height);
        for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
            printf("  %6.2f %6.2f %5.1f", (double)states[i].tip[1], (double)states[i].tip[2], (double)states[i].tilt);
        }
        printf("\n");
    }
}

/* ================================================================================================
 * The SVG side view (drawn with tools/svg_plot.c, the CLI's one SVG writer)
 * ============================================================================================== */

enum { SVG_WIDTH = 760, SVG_HEIGHT = 620, SVG_MARGIN = 56, SVG_LEGEND = 190, CURVE_COUNT = NOZZLE_COUNT + 1 };

/* Every curve (the four tips, then the ship's origin at index NOZZLE_COUNT) sampled once, in the side
 * view's plane: z forward (horizontal), y up. */
typedef struct ship_arcs {
    double time[ARC_SAMPLES];
    double z[CURVE_COUNT][ARC_SAMPLES], y[CURVE_COUNT][ARC_SAMPLES];
} ship_arcs;

static void sample_arcs(ship_run* run, ship_arcs* arcs) {
    for (int k = 0; k < ARC_SAMPLES; ++k) {
        float time = DEMO_TOTAL * (float)k / (float)(ARC_SAMPLES - 1), height;
        nozzle_state states[NOZZLE_COUNT];
        sample_ship(run, time, &height, states);
        arcs->time[k] = time;
        for (uint32_t i = 0; i < NOZZLE_COUNT; ++i) {
            arcs->z[i][k] = states[i].tip[2];
            arcs->y[i][k] = states[i].tip[1];
        }
        arcs->z[NOZZLE_COUNT][k] = 0.0;
        arcs->y[NOZZLE_COUNT][k] = height;
    }
}

/* The world window around every curve with even-metre edges, one scale for both axes. */
static svg_frame fit_view(const ship_arcs* arcs) {
    double z_min = 0.0, z_max = 0.0, y_min = 0.0, y_max = 0.0;
    for (uint32_t curve = 0; curve < CURVE_COUNT; ++curve)
        for (int k = 0; k < ARC_SAMPLES; ++k) {
            z_min = fmin(z_min, arcs->z[curve][k]), z_max = fmax(z_max, arcs->z[curve][k]);
            y_min = fmin(y_min, arcs->y[curve][k]), y_max = fmax(y_max, arcs->y[curve][k]);
        }
    svg_frame f;
    f.x0 = 2.0 * floor((z_min - 0.5) / 2.0);
    f.x1 = 2.0 * ceil((z_max + 0.5) / 2.0);
    f.y0 = 2.0 * floor((y_min - 0.5) / 2.0);
    f.y1 = 2.0 * ceil((y_max + 0.5) / 2.0);
    f.left = SVG_MARGIN + SVG_LEGEND;
    f.top = SVG_MARGIN;
    f.width = SVG_WIDTH - 2.0 * SVG_MARGIN - SVG_LEGEND;
    f.height = SVG_HEIGHT - 2.0 * SVG_MARGIN;
    svg_frame_fit_area(&f);
    return f;
}

static svg_stroke curve_stroke(uint32_t curve) {
    svg_stroke stroke = {curve == NOZZLE_COUNT ? "#888" : NOZZLES[curve].color, 2.0,
                         curve == NOZZLE_COUNT ? "6 4" : NULL, 0, 0};
    return stroke;
}

/* One polyline per curve, the cross-fade stretch as a wide translucent band under it, dots every
 * DEMO_TABLE_STEP on the tips, and "t = 0 s" / "t = 6 s" beside the first arc's ends. */
static void svg_arcs(const svg_canvas* c, const svg_frame* f, const ship_arcs* arcs) {
    const int dot_every = (ARC_SAMPLES - 1) / (int)lroundf(DEMO_TOTAL / DEMO_TABLE_STEP);
    for (uint32_t curve = 0; curve < CURVE_COUNT; ++curve) {
        const svg_stroke line = curve_stroke(curve);
        svg_polyline(c, f, arcs->z[curve], arcs->y[curve], ARC_SAMPLES, &line);
        int first = -1, count = 0;
        for (int k = 0; k < ARC_SAMPLES; ++k)
            if (arcs->time[k] >= DEMO_FADE_START && arcs->time[k] <= DEMO_FADE_START + DEMO_FADE) {
                if (first < 0) first = k;
                count++;
            }
        const svg_stroke band = {line.color, 9.0, NULL, 0.25, 1};
        if (first >= 0) svg_path(c, f, arcs->z[curve] + first, arcs->y[curve] + first, (size_t)count, &band);
        if (curve == NOZZLE_COUNT) continue;
        double z[ARC_SAMPLES], y[ARC_SAMPLES];
        size_t dots = 0;
        for (int k = 0; k < ARC_SAMPLES; k += dot_every, ++dots) {
            z[dots] = arcs->z[curve][k];
            y[dots] = arcs->y[curve][k];
        }
        svg_dots(c, f, z, y, dots, line.color, 2.6, NULL);
    }
    char label[32];
    const svg_font font = {11, NULL, NULL, 0, 0};
    svg_text(c, svg_frame_x(f, arcs->z[0][0]) + 8, svg_frame_y(f, arcs->y[0][0]) + 4, &font, "t = 0 s");
    snprintf(label, sizeof label, "t = %.0f s, hovering", (double)DEMO_TOTAL);
    svg_text(c, svg_frame_x(f, arcs->z[0][ARC_SAMPLES - 1]) + 8, svg_frame_y(f, arcs->y[0][ARC_SAMPLES - 1]) + 4, &font,
             label);
}

static void svg_legend(const svg_canvas* c) {
    char name[64], detail[64];
    double x = SVG_MARGIN - 30, y = SVG_MARGIN + 34;
    const svg_font heading = {12, NULL, NULL, 1, 0};
    svg_text(c, x, SVG_MARGIN + 10, &heading, "Legend");
    for (uint32_t curve = 0; curve < CURVE_COUNT; ++curve) {
        if (curve == NOZZLE_COUNT) {
            snprintf(name, sizeof name, "Thruster_Parent");
            snprintf(detail, sizeof detail, "origin, CUBICSPLINE lift");
        } else {
            snprintf(name, sizeof name, "Nozzle_%s tip", NOZZLES[curve].label);
            snprintf(detail, sizeof detail, "%s, %s", ga_interpolation_name(NOZZLES[curve].interpolation),
                     storage_name(NOZZLES[curve].storage));
        }
        const svg_stroke stroke = curve_stroke(curve);
        y += svg_legend_entry(c, x, y, &stroke, name, detail);
    }
    snprintf(name, sizeof name, "dots every %.2f s", (double)DEMO_TABLE_STEP);
    const svg_font muted = {12, NULL, c->theme->muted, 0, 0};
    svg_text(c, x, y, &muted, name);
    const svg_stroke band = {"#888", 9.0, NULL, 0.35, 1};
    snprintf(name, sizeof name, "cross-fade %.0f-%.0f s", (double)DEMO_FADE_START,
             (double)(DEMO_FADE_START + DEMO_FADE));
    svg_legend_entry(c, x + 2, y + 22, &band, name, "Takeoff -> Hover (mixer)");
}

/* Returns 0, or -1 when out of memory. */
static int svg_document(FILE* out, ship_run* run) {
    ship_arcs* arcs = (ship_arcs*)malloc(sizeof *arcs);
    if (!arcs) return -1;
    svg_canvas c;
    svg_begin(&c, out, svg_theme_light(), SVG_WIDTH, SVG_HEIGHT,
              "Cargo_Ship takeoff and hover: thruster nozzle exhaust arcs (side view, z/y)");
    sample_arcs(run, arcs);
    char title[128];
    snprintf(title, sizeof title, "Cargo_Ship takeoff, cross-fade to hover, %.0f s: nozzle exhaust tips (side view)",
             (double)DEMO_TOTAL);
    const svg_font heading = {16, NULL, NULL, 1, 0};
    svg_text(&c, SVG_MARGIN - 30, 30, &heading, title);
    const svg_frame view = fit_view(arcs);
    svg_grid(&c, &view, 1.0, 1.0);
    svg_axes(&c, &view, 2.0, 2.0, "z (m), forward", "y (m), up");
    svg_arcs(&c, &view, arcs);
    svg_legend(&c);
    svg_end(&c);
    free(arcs);
    return 0;
}

static ga_result write_svg(ship_run* run, const char* path) {
    char* text = NULL;
    size_t size = 0;
    FILE* out = open_memstream(&text, &size);
    if (!out) return GA_ERROR_OUT_OF_MEMORY;
    int failed = svg_document(out, run) != 0 || ferror(out) != 0;
    if (fclose(out) != 0) failed = 1;
    ga_result result = failed ? GA_ERROR_OUT_OF_MEMORY : ga_write_file_atomic(path, text, size);
    free(text);
    return result;
}

/* ================================================================================================
 * The command
 * ============================================================================================== */

static int run_demo(const char* glb_path, const char* svg_path) {
    ship_run run;
    ga_result result = write_ship(glb_path);
    if (result != GA_SUCCESS) return fail("cannot write", glb_path, result);
    result = open_run(glb_path, &run);
    if (result != GA_SUCCESS) return fail("cannot read back", glb_path, result);
    print_table(&run);
    result = write_svg(&run, svg_path);
    close_run(&run);
    if (result != GA_SUCCESS) return fail("cannot write", svg_path, result);
    printf("\nWrote:\n  %s\n  %s\n", glb_path, svg_path);
    return CLI_OK;
}

int cli_demo(int argc, char** argv) {
    const char* dir;
    int code = parse_arguments(argc, argv, &dir);
    if (code != CLI_OK) return code < 0 ? CLI_OK : code;
    char* glb_path = join_path(dir, "cargo_ship.glb");
    char* svg_path = join_path(dir, "cargo_ship_arcs.svg");
    if (!glb_path || !svg_path) {
        fputs("error: demo: out of memory\n", stderr);
        code = CLI_INVALID_INPUT;
    } else {
        code = run_demo(glb_path, svg_path);
    }
    free(glb_path);
    free(svg_path);
    return code;
}
