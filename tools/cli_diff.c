/* gltfanim diff A B: compares the animations of two assets (or two animations of one asset) in world
 * space with ga_diff (src/offline/diff.c): per animation pair and per node the position error at the
 * node origin and at ACL's shell points, the rotation, scale and morph weight errors; max, p99, mean
 * and the share of samples within the threshold. With --max-error E the exit status is 1 when a
 * position error exceeds E (the report is still written). Formats: an aligned table or JSON. */
#include "cli.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char verb[] = "diff";

enum { ANIMATION_ALL = -2, ANIMATION_NONE = -1 };

typedef struct diff_args {
    const char* path_a;
    const char* path_b;
    const char* animation_a; /* selector text: N, NAME or none; NULL = every animation */
    const char* animation_b; /* NULL = the same selector as A */
    ga_diff_options options;
    int json;
    int samples;      /* JSON: every sample's errors too */
    double max_error; /* < 0: none */
    const char* output;
    int quiet;
} diff_args;

/* One compared pair and its report. */
typedef struct diff_run {
    int32_t animation_a, animation_b; /* -1: the rest pose */
    ga_diff_report* report;
} diff_run;

static void print_help(void) {
    fputs("Usage: gltfanim diff A B [--animation N|NAME|none] [--animation-b M|NAME|none]\n"
          "                     [--fps F] [--shell D] [--threshold T] [--match index|name]\n"
          "                     [--format table|json] [--samples] [--max-error E] [-o OUT] [-q]\n"
          "\n"
          "Compares the animation of two glTF files (or two animations of one file: give the same\n"
          "file twice) in world space, the way ACL measures compression error. Each file is sampled\n"
          "by its own rig and clip and composed in double precision; every matched node is compared\n"
          "at the union of both animations' key times, the midpoints between them, 0, both\n"
          "durations and an optional --fps grid. Measures per node and time:\n"
          "  position  metres: the largest distance over the node origin and three virtual points\n"
          "            --shell D away along the node's world axes (ACL's shell)\n"
          "  origin    metres: the distance of the node origins alone\n"
          "  rotation  degrees: the angle between the world rotations\n"
          "  scale     relative: |la - lb| / max(la, lb) over the world axis lengths\n"
          "  weights   absolute: morph weight difference\n"
          "Statistics: max (with its node and time), p99 (nearest rank), mean, and the share of\n"
          "samples whose position error is <= --threshold.\n"
          "\n"
          "Options:\n"
          "  -a, --animation SEL    A's animation: an index, a name or 'none' (the rest pose); default:\n"
          "                         every animation, paired with B's by index (--match index) or by\n"
          "                         name (--match name)\n"
          "  -b, --animation-b SEL  B's animation (default: the same selector as --animation)\n"
          "  --fps F                also compare at 0, 1/F, 2/F, ... (0 < F <= 1e6; default: no grid)\n"
          "  --shell D              shell distance in metres (0 < D <= 1e6; default 0.03)\n"
          "  --threshold T          metres (0 < T <= 1e6; default 0.0001 = 0.01 cm)\n"
          "  --match MODE           index (default: node i of A with node i of B) or name (nodes\n"
          "                         with the same unique name; for files whose hierarchies differ)\n"
          "  -f, --format FORMAT    table (default) or json\n"
          "  --samples              json: also every sample's errors per node\n"
          "  --max-error E          exit 1 when a position error exceeds E metres (0 <= E <= 1e6)\n"
          "  -o, --output OUT       write the report to OUT (replaced atomically, also when\n"
          "                         --max-error is exceeded)\n"
          "  -q, --quiet            no notes on stderr\n"
          "  -h, --help             show this help and exit\n"
          "\n"
          "Exit status: 0 within --max-error (or none given), 1 a file could not be loaded or compared,\n"
          "or --max-error exceeded, 2 usage error.\n",
          stdout);
}

enum { OPT_FPS = 256, OPT_SHELL, OPT_THRESHOLD, OPT_MATCH, OPT_MAX_ERROR, OPT_SAMPLES };

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_arguments(int argc, char** argv, diff_args* o) {
    static const struct option options[] = {{"animation", required_argument, NULL, 'a'},
                                            {"animation-b", required_argument, NULL, 'b'},
                                            {"fps", required_argument, NULL, OPT_FPS},
                                            {"shell", required_argument, NULL, OPT_SHELL},
                                            {"threshold", required_argument, NULL, OPT_THRESHOLD},
                                            {"match", required_argument, NULL, OPT_MATCH},
                                            {"format", required_argument, NULL, 'f'},
                                            {"samples", no_argument, NULL, OPT_SAMPLES},
                                            {"max-error", required_argument, NULL, OPT_MAX_ERROR},
                                            {"output", required_argument, NULL, 'o'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":a:b:f:o:qh", options, &first)) != -1) {
        const char* value = cli_optarg();
        int code = CLI_OK;
        switch (c) {
        case 'h': print_help(); return CLI_OK;
        case 'a': o->animation_a = value; break;
        case 'b': o->animation_b = value; break;
        case OPT_FPS:
            code = cli_number_option(verb, "--fps", value, 0.0, 1e6, &o->options.fps);
            if (code == CLI_OK && !(o->options.fps > 0.0)) code = cli_usage(verb, "--fps must be > 0, got '%s'", value);
            break;
        case OPT_SHELL:
            code = cli_number_option(verb, "--shell", value, 0.0, 1e6, &o->options.shell);
            if (code == CLI_OK && !(o->options.shell > 0.0))
                code =
                    cli_usage(verb, "--shell must be > 0 (the origin alone is the 'origin' measure), got '%s'", value);
            break;
        case OPT_THRESHOLD:
            code = cli_number_option(verb, "--threshold", value, 0.0, 1e6, &o->options.threshold);
            if (code == CLI_OK && !(o->options.threshold > 0.0))
                code = cli_usage(verb, "--threshold must be > 0, got '%s'", value);
            break;
        case OPT_MATCH:
            if (strcmp(value, "index") == 0) o->options.match = GA_DIFF_MATCH_INDEX;
            else if (strcmp(value, "name") == 0) o->options.match = GA_DIFF_MATCH_NAME;
            else code = cli_usage(verb, "unknown --match '%s' (expected index or name)", value);
            break;
        case 'f':
            if (strcmp(value, "table") == 0) o->json = 0;
            else if (strcmp(value, "json") == 0) o->json = 1;
            else code = cli_usage(verb, "unknown format '%s' (expected table or json)", value);
            break;
        case OPT_SAMPLES: o->samples = 1; break;
        case OPT_MAX_ERROR: code = cli_number_option(verb, "--max-error", value, 0.0, 1e6, &o->max_error); break;
        case 'o': o->output = value; break;
        case 'q': o->quiet = 1; break;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    const int operands = argc - cli_optind();
    if (operands < 2) return cli_usage(verb, operands == 0 ? "missing files A and B" : "missing file B");
    if (operands > 2) return cli_usage(verb, "unexpected argument '%s'", argv[cli_optind() + 2]);
    o->path_a = argv[cli_optind()];
    o->path_b = argv[cli_optind() + 1];
    if (o->animation_b && !o->animation_a) return cli_usage(verb, "--animation-b needs --animation");
    if (o->samples && !o->json) return cli_usage(verb, "--samples needs --format json");
    return -1;
}

/* ---- animations -------------------------------------------------------------------------------- */

static int same_name(ga_string a, ga_string b) {
    return a.length == b.length && (a.length == 0 || memcmp(a.data, b.data, a.length) == 0);
}

/* An animation selector of file `side`: a name first ("2" may be a name), else an index, or none. */
static int select_animation(const ga_document* doc, const char* side, const char* text, int32_t* out) {
    if (strcmp(text, "none") == 0) {
        *out = ANIMATION_NONE;
        return CLI_OK;
    }
    return cli_find_animation(verb, doc, side, text, out);
}

/* The pairs to compare; *runs is malloc'ed. */
static int plan_runs(const diff_args* o, const ga_document* a, const ga_document* b, diff_run** runs, size_t* count) {
    *runs = NULL;
    *count = 0;
    if (o->animation_a) {
        diff_run run = {0, 0, NULL};
        int code = select_animation(a, "A", o->animation_a, &run.animation_a);
        if (code == CLI_OK)
            code = select_animation(b, "B", o->animation_b ? o->animation_b : o->animation_a, &run.animation_b);
        if (code != CLI_OK) return code;
        *runs = (diff_run*)malloc(sizeof run);
        if (!*runs) return CLI_INVALID_INPUT;
        (*runs)[0] = run;
        *count = 1;
        return CLI_OK;
    }
    if (a->animation_count == 0 && b->animation_count == 0) {
        *runs = (diff_run*)calloc(1, sizeof **runs);
        if (!*runs) return CLI_INVALID_INPUT;
        (*runs)[0].animation_a = (*runs)[0].animation_b = ANIMATION_NONE;
        *count = 1;
        if (!o->quiet) fprintf(stderr, "note: neither file has animations: comparing the rest poses\n");
        return CLI_OK;
    }
    if (o->options.match == GA_DIFF_MATCH_INDEX && a->animation_count != b->animation_count) {
        fprintf(stderr,
                "gltfanim %s: A has %u animations and B %u: pair them with --animation and --animation-b, or by "
                "name with --match name\n",
                verb, a->animation_count, b->animation_count);
        return CLI_INVALID_INPUT;
    }
    *runs = (diff_run*)calloc(a->animation_count ? a->animation_count : 1, sizeof **runs);
    if (!*runs) return CLI_INVALID_INPUT;
    for (uint32_t i = 0; i < a->animation_count; i++) {
        int32_t partner = -1;
        if (o->options.match == GA_DIFF_MATCH_INDEX) partner = (int32_t)i;
        else
            for (uint32_t j = 0; j < b->animation_count && partner < 0; j++)
                if (same_name(a->animations[i].name, b->animations[j].name)) partner = (int32_t)j;
        if (partner < 0) {
            if (!o->quiet)
                fprintf(stderr, "note: animation %u '%s' of A has no animation of the same name in B\n", i,
                        a->animations[i].name.data);
            continue;
        }
        (*runs)[*count].animation_a = (int32_t)i;
        (*runs)[*count].animation_b = partner;
        (*count)++;
    }
    if (*count == 0) {
        fprintf(stderr, "gltfanim %s: no animation of A has a namesake in B\n", verb);
        return CLI_INVALID_INPUT;
    }
    return CLI_OK;
}

/* ---- output ------------------------------------------------------------------------------------ */

static const char* const measure_units[GA_DIFF_MEASURE_COUNT] = {"m", "m", "deg", "rel", "abs"};

static const char* node_name(const ga_document* doc, int32_t node) {
    if (node < 0 || (uint32_t)node >= doc->node_count || doc->nodes[node].name.length == 0) return "(unnamed)";
    return doc->nodes[node].name.data;
}

static void print_animation_label(FILE* out, const ga_document* doc, int32_t animation) {
    if (animation < 0) {
        fputs("rest pose", out);
        return;
    }
    fprintf(out, "%d", animation);
    if (doc->animations[animation].name.length) fprintf(out, " '%s'", doc->animations[animation].name.data);
}

static void print_table(FILE* out, const diff_args* o, const ga_document* a, const ga_document* b, const diff_run* runs,
                        size_t count) {
    const ga_diff_report* first = runs[0].report;
    fprintf(out, "A: %s\nB: %s\n", o->path_a, o->path_b);
    fprintf(out, "shell %g m, threshold %g m, match by %s, fps %s", first->shell, first->threshold,
            first->match == GA_DIFF_MATCH_NAME ? "name" : "index", first->fps > 0.0 ? "" : "none");
    if (first->fps > 0.0) fprintf(out, "%g", first->fps);
    fputc('\n', out);
    for (size_t r = 0; r < count; r++) {
        const ga_diff_report* d = runs[r].report;
        fputs("\nanimation ", out);
        print_animation_label(out, a, runs[r].animation_a);
        fputs(" vs ", out);
        print_animation_label(out, b, runs[r].animation_b);
        fprintf(out, ": %u times x %u nodes, durations %g s / %g s", d->time_count, d->node_count,
                (double)d->duration_a, (double)d->duration_b);
        if (d->unmatched_a || d->unmatched_b)
            fprintf(out, ", unmatched nodes: %u in A, %u in B", d->unmatched_a, d->unmatched_b);
        fputc('\n', out);
        fprintf(out, "  %-16s %12s %12s %12s  %-24s %10s\n", "measure", "max", "p99", "mean", "worst node", "at (s)");
        for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++) {
            char label[32];
            snprintf(label, sizeof label, "%s (%s)", ga_diff_measure_name((ga_diff_measure)m), measure_units[m]);
            const ga_diff_stats* s = &d->stats[m];
            fprintf(out, "  %-16s %12.6g %12.6g %12.6g  %-24.24s %10.6g\n", label, s->max, s->p99, s->mean,
                    s->max > 0.0 ? node_name(a, s->max_node) : "-", s->max > 0.0 ? (double)s->max_time : 0.0);
        }
        fprintf(out, "  within threshold: %.4f %% of %llu samples\n", 100.0 * d->under_threshold,
                (unsigned long long)d->time_count * d->node_count);
        if (d->node_count == 0) continue;
        fprintf(out, "\n  %5s %-24s %12s %12s %12s %12s %10s %10s %9s\n", "node", "name", "position max", "p99",
                "origin max", "rotation max", "scale max", "weights", "within %");
        for (uint32_t i = 0; i < d->node_count; i++) {
            const ga_diff_node* n = &d->nodes[i];
            fprintf(out, "  %5d %-24.24s %12.6g %12.6g %12.6g %12.6g %10.4g %10.4g %9.4f\n", n->node_a,
                    node_name(a, n->node_a), n->stats[GA_DIFF_POSITION].max, n->stats[GA_DIFF_POSITION].p99,
                    n->stats[GA_DIFF_ORIGIN].max, n->stats[GA_DIFF_ROTATION].max, n->stats[GA_DIFF_SCALE].max,
                    n->stats[GA_DIFF_WEIGHTS].max, 100.0 * n->under_threshold);
        }
    }
}

static void json_stats(FILE* out, const ga_document* a, const ga_diff_stats* s, int with_node) {
    fputs("{\"max\": ", out);
    cli_json_float(out, s->max);
    fputs(", \"p99\": ", out);
    cli_json_float(out, s->p99);
    fputs(", \"mean\": ", out);
    cli_json_float(out, s->mean);
    fputs(", \"maxTime\": ", out);
    cli_json_float(out, (double)s->max_time);
    if (with_node) {
        fprintf(out, ", \"maxNode\": %d, \"maxNodeName\": ", s->max_node);
        if (s->max_node >= 0) cli_json_name(out, a->nodes[s->max_node].name);
        else fputs("\"\"", out);
    }
    fputc('}', out);
}

static void json_animation_ref(FILE* out, const char* key, const ga_document* doc, int32_t animation) {
    fprintf(out, "\"%s\": %d, \"%sName\": ", key, animation, key);
    if (animation >= 0) cli_json_name(out, doc->animations[animation].name);
    else fputs("\"\"", out);
}

static void print_json(FILE* out, const diff_args* o, const ga_document* a, const ga_document* b, const diff_run* runs,
                       size_t count, double worst) {
    const ga_diff_report* first = runs[0].report;
    fprintf(out, "{\n  \"generator\": \"gltfanim %s\",\n  \"a\": ", ga_version());
    cli_json_string(out, o->path_a, strlen(o->path_a));
    fputs(",\n  \"b\": ", out);
    cli_json_string(out, o->path_b, strlen(o->path_b));
    fputs(",\n  \"shell\": ", out);
    cli_json_float(out, first->shell);
    fputs(", \"threshold\": ", out);
    cli_json_float(out, first->threshold);
    fputs(", \"fps\": ", out);
    cli_json_float(out, first->fps);
    fprintf(out, ", \"match\": \"%s\",\n  \"maxError\": ", first->match == GA_DIFF_MATCH_NAME ? "name" : "index");
    if (o->max_error >= 0.0) cli_json_float(out, o->max_error);
    else fputs("null", out);
    fputs(", \"worstPosition\": ", out);
    cli_json_float(out, worst);
    fprintf(out, ", \"exceeded\": %s,\n  \"animations\": [",
            o->max_error >= 0.0 && worst > o->max_error ? "true" : "false");
    for (size_t r = 0; r < count; r++) {
        const ga_diff_report* d = runs[r].report;
        fputs(r ? ",\n    {" : "\n    {", out);
        json_animation_ref(out, "animationA", a, runs[r].animation_a);
        fputs(", ", out);
        json_animation_ref(out, "animationB", b, runs[r].animation_b);
        fputs(",\n     \"durationA\": ", out);
        cli_json_float(out, (double)d->duration_a);
        fputs(", \"durationB\": ", out);
        cli_json_float(out, (double)d->duration_b);
        fprintf(out, ", \"times\": %u, \"nodes\": %u, \"unmatchedA\": %u, \"unmatchedB\": %u, \"underThreshold\": ",
                d->time_count, d->node_count, d->unmatched_a, d->unmatched_b);
        cli_json_float(out, d->under_threshold);
        for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++) {
            fprintf(out, ",\n     \"%s\": ", ga_diff_measure_name((ga_diff_measure)m));
            json_stats(out, a, &d->stats[m], 1);
        }
        if (o->samples) {
            fputs(",\n     \"sampleTimes\": [", out);
            for (uint32_t t = 0; t < d->time_count; t++) {
                if (t) fputs(", ", out);
                cli_json_float(out, (double)d->times[t]);
            }
            fputc(']', out);
        }
        fputs(",\n     \"perNode\": [", out);
        for (uint32_t i = 0; i < d->node_count; i++) {
            const ga_diff_node* n = &d->nodes[i];
            fprintf(out, "%s\n      {\"nodeA\": %d, \"nodeB\": %d, \"name\": ", i ? "," : "", n->node_a, n->node_b);
            cli_json_name(out, a->nodes[n->node_a].name);
            fputs(", \"underThreshold\": ", out);
            cli_json_float(out, n->under_threshold);
            for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++) {
                fprintf(out, ",\n       \"%s\": ", ga_diff_measure_name((ga_diff_measure)m));
                json_stats(out, a, &n->stats[m], 0);
            }
            if (o->samples) {
                fputs(",\n       \"errors\": {", out);
                for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++) {
                    fprintf(out, "%s\"%s\": [", m ? ", " : "", ga_diff_measure_name((ga_diff_measure)m));
                    for (uint32_t t = 0; t < d->time_count; t++) {
                        if (t) fputs(", ", out);
                        cli_json_float(out, (double)ga_diff_error(d, i, t, (ga_diff_measure)m));
                    }
                    fputc(']', out);
                }
                fputc('}', out);
            }
            fputc('}', out);
        }
        fputs(d->node_count ? "\n     ]}" : "]}", out);
    }
    fputs("\n  ]\n}\n", out);
}

/* ---- the command ------------------------------------------------------------------------------- */

typedef struct load_notes {
    const char* path;
    unsigned reported; /* errors that do not block loading, counted, not printed */
} load_notes;

/* Only what makes the load fail is printed; validation errors the load policy lets through (a mesh's
 * weights, say) do not change the animation and would bury the report. */
static void print_load_diagnostic(void* user, const ga_diagnostic* d) {
    load_notes* notes = (load_notes*)user;
    if (d->severity != GA_SEVERITY_ERROR) return;
    if (!ga_diagnostic_blocks_loading(d)) {
        notes->reported++;
        return;
    }
    fprintf(stderr, "error: %s", d->code);
    if (d->pointer) fprintf(stderr, " at %s", d->pointer[0] ? d->pointer : "(root)");
    else if (d->offset >= 0) fprintf(stderr, " at offset %lld", (long long)d->offset);
    fprintf(stderr, ": %s\n", d->message);
}

static int load(const char* path, int quiet, ga_document** out) {
    load_notes notes = {path, 0};
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = print_load_diagnostic;
    options.diagnostic_user = &notes;
    const ga_result result = ga_load_file(&options, path, out);
    if (result != GA_SUCCESS) {
        fprintf(stderr, "error: cannot load %s: %s\n", path, ga_result_string(result));
        return CLI_INVALID_INPUT;
    }
    if (notes.reported && !quiet)
        fprintf(stderr,
                "note: %s has %u validation errors that do not block loading ('gltfanim validate' lists them)\n", path,
                notes.reported);
    return CLI_OK;
}

static void print_diff_diagnostic(void* user, const ga_diagnostic* d) {
    if (d->severity != GA_SEVERITY_ERROR) return;
    (*(unsigned*)user)++;
    fprintf(stderr, "gltfanim %s: %s: %s\n", verb, d->code, d->message);
}

static int compare(const diff_args* o, const ga_document* a, const ga_document* b, diff_run* runs, size_t count) {
    ga_diff_options options = o->options;
    unsigned printed = 0;
    options.diagnostic = print_diff_diagnostic;
    options.diagnostic_user = &printed;
    for (size_t r = 0; r < count; r++) {
        const ga_result result = ga_diff(a, runs[r].animation_a, b, runs[r].animation_b, &options, &runs[r].report);
        if (result != GA_SUCCESS) {
            if (!printed) fprintf(stderr, "gltfanim %s: cannot compare: %s\n", verb, ga_result_string(result));
            return CLI_INVALID_INPUT;
        }
        if (!o->quiet && runs[r].report->node_count == 0)
            fprintf(stderr, "note: no node of A has a partner in B (nodes need unique names with --match name)\n");
    }
    return CLI_OK;
}

int cli_diff(int argc, char** argv) {
    diff_args o;
    memset(&o, 0, sizeof o);
    o.max_error = -1.0;
    int code = parse_arguments(argc, argv, &o);
    if (code >= 0) return code;
    ga_document *a = NULL, *b = NULL;
    code = load(o.path_a, o.quiet, &a);
    if (code == CLI_OK) code = load(o.path_b, o.quiet, &b);
    diff_run* runs = NULL;
    size_t count = 0;
    if (code == CLI_OK) code = plan_runs(&o, a, b, &runs, &count);
    if (code == CLI_OK) code = compare(&o, a, b, runs, count);
    if (code == CLI_OK) {
        double worst = 0.0;
        size_t worst_run = 0;
        for (size_t r = 0; r < count; r++)
            if (runs[r].report->stats[GA_DIFF_POSITION].max > worst) {
                worst = runs[r].report->stats[GA_DIFF_POSITION].max;
                worst_run = r;
            }
        cli_output output;
        code = cli_output_begin(verb, o.output, &output);
        if (code == CLI_OK) {
            if (o.json) print_json(stdout, &o, a, b, runs, count, worst);
            else print_table(stdout, &o, a, b, runs, count);
            code = cli_output_end(verb, &output, CLI_OK);
        }
        if (code == CLI_OK && o.max_error >= 0.0 && worst > o.max_error) {
            const ga_diff_stats* s = &runs[worst_run].report->stats[GA_DIFF_POSITION];
            fprintf(stderr, "gltfanim %s: position error %.9g m exceeds --max-error %g (animation ", verb, worst,
                    o.max_error);
            print_animation_label(stderr, a, runs[worst_run].animation_a);
            fprintf(stderr, ", node %d '%s' at %.9g s)\n", s->max_node, node_name(a, s->max_node), (double)s->max_time);
            code = CLI_INVALID_INPUT;
        }
    }
    for (size_t r = 0; r < count; r++) ga_diff_report_free(runs[r].report);
    free(runs);
    ga_document_free(a);
    ga_document_free(b);
    return code;
}
