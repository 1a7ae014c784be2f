/* gltfanim inspect: a summary of a glTF file as aligned tables (like gltf-transform inspect) or JSON. */
#include "cli.h"

#include <getopt.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__)
#    define CLI_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#    define CLI_PRINTF(f, a)
#endif

enum { MAX_TREE_INDENT = 32, MAX_WEIGHTS_SHOWN = 4 };

typedef enum output_format { FORMAT_TABLE, FORMAT_JSON } output_format;

typedef struct inspect_options {
    const char* path;
    output_format format;
    const char* output; /* -o FILE */
    int quiet;          /* -q: no warnings */
} inspect_options;

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static const char verb[] = "inspect";

static void print_help(void) {
    fputs("Usage: gltfanim inspect FILE [-f table|json] [-o OUT] [-q]\n"
          "\n"
          "Prints a summary of a glTF 2.0 file (.gltf or .glb): an overview, the scenes with their\n"
          "node tree, meshes, skins and animations (channels, samplers, duration, keys, interpolations,\n"
          "target paths, output component types and data size). The file is parsed and its structure\n"
          "checked (references, hierarchy, buffers), but the semantic checks of 'gltfanim validate' are\n"
          "not run, so files with validation errors can still be inspected.\n"
          "\n"
          "Arguments:\n"
          "  FILE                 a .gltf or .glb file\n"
          "\n"
          "Options:\n"
          "  -f, --format FORMAT  table (default) or json (one JSON document, see docs/CLI.md)\n"
          "  -o, --output OUT     write the output to OUT (replaced atomically, only on success)\n"
          "  -q, --quiet          no loader warnings on stderr (errors are still printed)\n"
          "  -h, --help           show this help and exit\n"
          "\n"
          "Absent names print as '-' in tables and \"\" in JSON; absent indices (a root's parent, a\n"
          "node without mesh) as '-' in tables and -1 in JSON, as in 'gltfanim sample'.\n"
          "\n"
          "Exit status: 0 success, 1 the file could not be loaded, 2 usage error.\n",
          stdout);
}

static int parse_format(const char* text, output_format* format) {
    if (strcmp(text, "table") == 0) {
        *format = FORMAT_TABLE;
        return CLI_OK;
    }
    if (strcmp(text, "json") == 0) {
        *format = FORMAT_JSON;
        return CLI_OK;
    }
    return cli_usage(verb, "unknown format '%s' (expected table or json)", text);
}

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_arguments(int argc, char** argv, inspect_options* options) {
    static const struct option long_options[] = {{"format", required_argument, NULL, 'f'},
                                                 {"output", required_argument, NULL, 'o'},
                                                 {"quiet", no_argument, NULL, 'q'},
                                                 {"help", no_argument, NULL, 'h'},
                                                 {NULL, 0, NULL, 0}};
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":f:o:qh", long_options, &first)) != -1) {
        int code = CLI_OK;
        switch (c) {
        case 'h': print_help(); return CLI_OK;
        case 'f': code = parse_format(cli_optarg(), &options->format); break;
        case 'o': options->output = cli_optarg(); break;
        case 'q': options->quiet = 1; break;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    int code = cli_one_operand(verb, argc, argv, &options->path);
    return code == CLI_OK ? -1 : code;
}

/* ================================================================================================
 * Derived numbers
 * ============================================================================================== */

/* Output component types, in display order. */
enum {
    TYPE_F32,
    TYPE_I8,
    TYPE_I8N,
    TYPE_U8,
    TYPE_U8N,
    TYPE_I16,
    TYPE_I16N,
    TYPE_U16,
    TYPE_U16N,
    TYPE_U32,
    TYPE_LABEL_COUNT
};
static const char* const type_labels[TYPE_LABEL_COUNT] = {"f32", "i8",   "i8n", "u8",   "u8n",
                                                          "i16", "i16n", "u16", "u16n", "u32"};

static int type_slot(ga_component_type type, int normalized) {
    switch (type) {
    case GA_COMPONENT_FLOAT: return TYPE_F32;
    case GA_COMPONENT_BYTE: return normalized ? TYPE_I8N : TYPE_I8;
    case GA_COMPONENT_UNSIGNED_BYTE: return normalized ? TYPE_U8N : TYPE_U8;
    case GA_COMPONENT_SHORT: return normalized ? TYPE_I16N : TYPE_I16;
    case GA_COMPONENT_UNSIGNED_SHORT: return normalized ? TYPE_U16N : TYPE_U16;
    case GA_COMPONENT_UNSIGNED_INT: return TYPE_U32;
    default: return -1;
    }
}

enum { INTERPOLATION_COUNT = 3, PATH_COUNT = 6 };

typedef struct animation_stats {
    double duration;         /* largest input max over the channels */
    uint64_t keys;           /* sum of input counts over the samplers */
    uint64_t bytes;          /* stored bytes of the input and output accessors, each counted once */
    unsigned interpolations; /* bit per ga_interpolation */
    unsigned paths;          /* bit per ga_path */
    unsigned output_types;   /* bit per type slot */
} animation_stats;

static const ga_accessor* find_accessor(const ga_document* doc, int32_t index) {
    return index >= 0 && (uint32_t)index < doc->accessor_count ? &doc->accessors[index] : NULL;
}

static const ga_animation_sampler* find_sampler(const ga_animation* animation, int32_t index) {
    return index >= 0 && (uint32_t)index < animation->sampler_count ? &animation->samplers[index] : NULL;
}

/* Bytes an accessor stores: its dense elements plus its sparse indices and values. */
static uint64_t accessor_bytes(const ga_accessor* accessor) {
    uint64_t element = ga_accessor_element_size(accessor);
    uint64_t bytes = accessor->buffer_view >= 0 ? (uint64_t)accessor->count * element : 0;
    const ga_accessor_sparse* sparse = &accessor->sparse;
    if (sparse->count > 0)
        bytes += (uint64_t)sparse->count * (ga_component_size(sparse->indices_component_type) + element);
    return bytes;
}

/* The last key time: the declared max, else the last element. */
static double input_end(const ga_document* doc, int32_t index) {
    const ga_accessor* input = find_accessor(doc, index);
    if (!input || input->count == 0) return 0.0;
    if (input->has_max) return input->max[0];
    float last[16] = {0};
    if (ga_accessor_read_float(doc, (uint32_t)index, input->count - 1, last, 16) != GA_SUCCESS) return 0.0;
    return last[0];
}

/* `stamp[accessor]` == `mark` when the accessor was already counted for this animation. */
static void count_accessor(const ga_document* doc, int32_t index, uint32_t* stamp, uint32_t mark,
                           animation_stats* stats) {
    const ga_accessor* accessor = find_accessor(doc, index);
    if (!accessor || stamp[index] == mark) return;
    stamp[index] = mark;
    stats->bytes += accessor_bytes(accessor);
}

static void add_sampler_stats(const ga_document* doc, const ga_animation_sampler* sampler, uint32_t* stamp,
                              uint32_t mark, animation_stats* stats) {
    const ga_accessor* input = find_accessor(doc, sampler->input);
    const ga_accessor* output = find_accessor(doc, sampler->output);
    if (input) stats->keys += input->count;
    if ((unsigned)sampler->interpolation < INTERPOLATION_COUNT) stats->interpolations |= 1u << sampler->interpolation;
    if (output) {
        int slot = type_slot(output->component_type, output->normalized);
        if (slot >= 0) stats->output_types |= 1u << slot;
    }
    count_accessor(doc, sampler->input, stamp, mark, stats);
    count_accessor(doc, sampler->output, stamp, mark, stats);
}

static animation_stats compute_stats(const ga_document* doc, uint32_t index, uint32_t* stamp) {
    const ga_animation* animation = &doc->animations[index];
    animation_stats stats;
    memset(&stats, 0, sizeof stats);
    for (uint32_t s = 0; s < animation->sampler_count; s++)
        add_sampler_stats(doc, &animation->samplers[s], stamp, index + 1, &stats);
    for (uint32_t c = 0; c < animation->channel_count; c++) {
        const ga_animation_channel* channel = &animation->channels[c];
        if ((unsigned)channel->path < PATH_COUNT) stats.paths |= 1u << channel->path;
        const ga_animation_sampler* sampler = find_sampler(animation, channel->sampler);
        if (!sampler) continue;
        double end = input_end(doc, sampler->input);
        if (end > stats.duration) stats.duration = end;
    }
    return stats;
}

/* Stats of every animation (NULL on allocation failure; a document without animations gets a
 * one-element array so NULL always means failure). */
static animation_stats* compute_all_stats(const ga_document* doc) {
    animation_stats* all = calloc(doc->animation_count ? doc->animation_count : 1, sizeof *all);
    uint32_t* stamp = calloc(doc->accessor_count ? doc->accessor_count : 1, sizeof *stamp);
    if (!all || !stamp) {
        free(all);
        free(stamp);
        return NULL;
    }
    for (uint32_t a = 0; a < doc->animation_count; a++) all[a] = compute_stats(doc, a, stamp);
    free(stamp);
    return all;
}

static const char* interpolation_label(unsigned bit) { return ga_interpolation_name((ga_interpolation)bit); }
static const char* path_label(unsigned bit) { return ga_path_name((ga_path)bit); }
static const char* type_label(unsigned bit) { return type_labels[bit]; }

/* ================================================================================================
 * Scene tree walk (iterative: input depth never reaches the C stack)
 * ============================================================================================== */

typedef struct tree_entry {
    uint32_t node;
    uint32_t depth;
} tree_entry;

typedef struct tree_walk {
    const ga_document* doc;
    tree_entry* stack; /* node_count entries: each node is pushed at most once per scene */
    size_t top;
    uint32_t* stamp;   /* stamp[node] == mark once pushed in the current scene */
    uint32_t mark;     /* bumped for every walk */
    uint8_t* in_scene; /* 1 for nodes reachable from some scene */
} tree_walk;

static int tree_walk_init(tree_walk* walk, const ga_document* doc) {
    size_t count = doc->node_count ? doc->node_count : 1;
    walk->doc = doc;
    walk->stack = malloc(count * sizeof *walk->stack);
    walk->stamp = calloc(count, sizeof *walk->stamp);
    walk->in_scene = calloc(count, 1);
    walk->top = 0;
    walk->mark = 0;
    return walk->stack && walk->stamp && walk->in_scene;
}

static void tree_walk_free(tree_walk* walk) {
    free(walk->stack);
    free(walk->stamp);
    free(walk->in_scene);
}

static void tree_push(tree_walk* walk, uint32_t node, uint32_t depth) {
    if (node >= walk->doc->node_count || walk->stamp[node] == walk->mark) return;
    walk->stamp[node] = walk->mark;
    walk->in_scene[node] = 1;
    walk->stack[walk->top].node = node;
    walk->stack[walk->top].depth = depth;
    walk->top++;
}

/* Starts the walk of scene `index`: roots pushed in reverse so that they pop in order. */
static void tree_begin(tree_walk* walk, uint32_t index) {
    const ga_scene* scene = &walk->doc->scenes[index];
    walk->mark++;
    walk->top = 0;
    for (uint32_t i = scene->node_count; i-- > 0;) tree_push(walk, scene->nodes[i], 0);
}

/* Pops the next node in depth-first pre-order; returns 0 when the scene is done. */
static int tree_next(tree_walk* walk, tree_entry* out) {
    if (walk->top == 0) return 0;
    *out = walk->stack[--walk->top];
    const ga_node* node = &walk->doc->nodes[out->node];
    for (uint32_t i = node->children_count; i-- > 0;) tree_push(walk, node->children[i], out->depth + 1);
    return 1;
}

/* Counts the nodes of every scene (and fills in_scene). */
static void count_scene_nodes(tree_walk* walk, uint32_t* counts) {
    for (uint32_t s = 0; s < walk->doc->scene_count; s++) {
        tree_entry entry;
        counts[s] = 0;
        tree_begin(walk, s);
        while (tree_next(walk, &entry)) counts[s]++;
    }
}

static uint32_t count_outside(const tree_walk* walk) {
    uint32_t outside = 0;
    for (uint32_t n = 0; n < walk->doc->node_count; n++) outside += walk->in_scene[n] ? 0u : 1u;
    return outside;
}

/* ================================================================================================
 * Tables
 * ============================================================================================== */

typedef struct table {
    size_t columns;
    const char* const* headers;
    const char* align; /* 'l' or 'r' per column */
    char** cells;      /* rows * columns, owned; NULL = empty */
    size_t rows, capacity;
    int failed; /* an allocation failed */
} table;

static void table_init(table* t, size_t columns, const char* const* headers, const char* align) {
    memset(t, 0, sizeof *t);
    t->columns = columns;
    t->headers = headers;
    t->align = align;
}

static void table_free(table* t) {
    for (size_t i = 0; i < t->rows * t->columns; i++) free(t->cells[i]);
    free(t->cells);
}

static void table_add_row(table* t) {
    if (t->failed) return;
    if (t->rows == t->capacity) {
        size_t capacity = t->capacity ? t->capacity * 2 : 16;
        char** cells = realloc(t->cells, capacity * t->columns * sizeof *cells);
        if (!cells) {
            t->failed = 1;
            return;
        }
        t->cells = cells;
        t->capacity = capacity;
    }
    memset(&t->cells[t->rows * t->columns], 0, t->columns * sizeof *t->cells);
    t->rows++;
}

/* Sets a cell of the last row. */
CLI_PRINTF(3, 4)
static void table_cell(table* t, size_t column, const char* format, ...) {
    if (t->failed || t->rows == 0) return;
    va_list args;
    va_start(args, format);
    int length = vsnprintf(NULL, 0, format, args);
    va_end(args);
    char* text = length >= 0 ? malloc((size_t)length + 1) : NULL;
    if (!text) {
        t->failed = 1;
        return;
    }
    va_start(args, format);
    vsnprintf(text, (size_t)length + 1, format, args);
    va_end(args);
    t->cells[(t->rows - 1) * t->columns + column] = text;
}

/* A name for the terminal: control characters (and NUL) become '?'. */
static void table_cell_name(table* t, size_t column, ga_string name) {
    if (name.length == 0) { /* absent: "-", as `gltfanim sample` prints it */
        table_cell(t, column, "-");
        return;
    }
    char* text = malloc(name.length + 1);
    if (!text) {
        t->failed = 1;
        return;
    }
    for (size_t i = 0; i < name.length; i++) {
        unsigned char c = (unsigned char)name.data[i];
        text[i] = c < 0x20 || c == 0x7f ? '?' : (char)c;
    }
    text[name.length] = '\0';
    table_cell(t, column, "%s", text);
    free(text);
}

/* Display width of UTF-8 text: one column per code point. */
static size_t text_width(const char* text) {
    size_t width = 0;
    for (const unsigned char* p = (const unsigned char*)text; *p; p++) width += (*p & 0xC0) != 0x80;
    return width;
}

static void print_padding(size_t count) {
    for (size_t i = 0; i < count; i++) putchar(' ');
}

/* Prints one row; padding is written lazily so that lines have no trailing spaces. */
static void print_row(const table* t, const char* const* texts, const size_t* widths) {
    size_t pending = 0;
    for (size_t c = 0; c < t->columns; c++) {
        const char* text = texts[c] ? texts[c] : "";
        size_t padding = widths[c] - text_width(text);
        if (c > 0) pending += 2;
        if (t->align[c] == 'r') pending += padding;
        if (text[0]) {
            print_padding(pending);
            fputs(text, stdout);
            pending = 0;
        }
        if (t->align[c] != 'r') pending += padding;
    }
    putchar('\n');
}

static void print_rule(const table* t, const size_t* widths) {
    for (size_t c = 0; c < t->columns; c++) {
        if (c > 0) fputs("  ", stdout);
        for (size_t i = 0; i < widths[c]; i++) putchar('-');
    }
    putchar('\n');
}

static void column_widths(const table* t, size_t* widths) {
    for (size_t c = 0; c < t->columns; c++) {
        widths[c] = text_width(t->headers[c]);
        for (size_t r = 0; r < t->rows; r++) {
            const char* cell = t->cells[r * t->columns + c];
            size_t width = cell ? text_width(cell) : 0;
            if (width > widths[c]) widths[c] = width;
        }
    }
}

/* Prints the table, or `empty` when it has no rows. Returns 0 after an allocation failure. */
static int table_print(const table* t, const char* empty) {
    if (t->failed) return 0;
    if (t->rows == 0) {
        printf("%s\n", empty);
        return 1;
    }
    size_t* widths = malloc(t->columns * sizeof *widths);
    if (!widths) return 0;
    column_widths(t, widths);
    print_row(t, t->headers, widths);
    print_rule(t, widths);
    for (size_t r = 0; r < t->rows; r++) print_row(t, (const char* const*)&t->cells[r * t->columns], widths);
    free(widths);
    return 1;
}

/* Sets a cell to the comma-separated labels of the set bits of `mask` ("-" when none). */
static void table_cell_mask(table* t, size_t column, unsigned mask, unsigned bits, const char* (*label)(unsigned)) {
    char text[256] = "";
    size_t used = 0;
    for (unsigned bit = 0; bit < bits; bit++) {
        if (!(mask & (1u << bit))) continue;
        int n = snprintf(text + used, sizeof text - used, "%s%s", used ? "," : "", label(bit));
        if (n < 0 || (size_t)n >= sizeof text - used) break;
        used += (size_t)n;
    }
    table_cell(t, column, "%s", used ? text : "-");
}

static void table_cell_bytes(table* t, size_t column, uint64_t bytes) {
    if (bytes < 1024) table_cell(t, column, "%llu B", (unsigned long long)bytes);
    else if (bytes < 1024 * 1024) table_cell(t, column, "%.1f KiB", (double)bytes / 1024.0);
    else table_cell(t, column, "%.1f MiB", (double)bytes / (1024.0 * 1024.0));
}

static void table_cell_index(table* t, size_t column, int32_t index) {
    if (index >= 0) table_cell(t, column, "%d", (int)index);
    else table_cell(t, column, "-");
}

static void table_cell_strings(table* t, size_t column, const ga_string* strings, uint32_t count) {
    size_t length = 1;
    for (uint32_t i = 0; i < count; i++) length += strings[i].length + 2;
    char* text = malloc(length);
    if (!text) {
        t->failed = 1;
        return;
    }
    size_t used = 0;
    for (uint32_t i = 0; i < count; i++) {
        if (i > 0) text[used++] = ',', text[used++] = ' ';
        if (strings[i].length) memcpy(text + used, strings[i].data, strings[i].length);
        used += strings[i].length;
    }
    text[used] = '\0';
    ga_string joined = {text, used};
    if (count > 0) table_cell_name(t, column, joined);
    else table_cell(t, column, "none");
    free(text);
}

/* ================================================================================================
 * Table sections
 * ============================================================================================== */

static void print_heading(const char* title, int color, int first) {
    if (!first) putchar('\n');
    if (color) printf("\x1b[1m%s\x1b[0m\n", title);
    else printf("%s\n", title);
}

static void overview_row(table* t, const char* key) {
    table_add_row(t);
    table_cell(t, 0, "%s", key);
}

static void overview_text(table* t, const char* key, ga_string value) {
    overview_row(t, key);
    table_cell_name(t, 1, value);
}

static void overview_number(table* t, const char* key, uint64_t value) {
    overview_row(t, key);
    table_cell(t, 1, "%llu", (unsigned long long)value);
}

static void overview_counts(table* t, const ga_document* doc) {
    overview_number(t, "scenes", doc->scene_count);
    overview_row(t, "defaultScene");
    table_cell_index(t, 1, doc->scene);
    overview_number(t, "nodes", doc->node_count);
    overview_number(t, "meshes", doc->mesh_count);
    overview_number(t, "skins", doc->skin_count);
    overview_number(t, "accessors", doc->accessor_count);
    overview_number(t, "animations", doc->animation_count);
    overview_number(t, "materials", doc->material_count);
    overview_number(t, "cameras", doc->camera_count);
    overview_number(t, "lights", doc->light_count);
}

static int print_overview(const ga_document* doc) {
    static const char* const headers[] = {"key", "value"};
    table t;
    table_init(&t, 2, headers, "ll");
    overview_text(&t, "version", doc->asset.version);
    if (doc->asset.min_version.length) overview_text(&t, "minVersion", doc->asset.min_version);
    overview_text(&t, "generator", doc->asset.generator);
    if (doc->asset.copyright.length) overview_text(&t, "copyright", doc->asset.copyright);
    overview_row(&t, "kind");
    table_cell(&t, 1, "%s", doc->is_glb ? "glb" : "gltf");
    overview_number(&t, "jsonBytes", doc->json_bytes);
    overview_number(&t, "binaryBytes", doc->binary_bytes);
    overview_counts(&t, doc);
    overview_row(&t, "extensionsUsed");
    table_cell_strings(&t, 1, doc->extensions_used, doc->extensions_used_count);
    overview_row(&t, "extensionsRequired");
    table_cell_strings(&t, 1, doc->extensions_required, doc->extensions_required_count);
    int ok = table_print(&t, "");
    table_free(&t);
    return ok;
}

static int print_scene_table(const ga_document* doc, const uint32_t* counts) {
    static const char* const headers[] = {"#", "name", "roots", "nodes", "default"};
    table t;
    table_init(&t, 5, headers, "rlrrl");
    for (uint32_t s = 0; s < doc->scene_count; s++) {
        table_add_row(&t);
        table_cell(&t, 0, "%u", s);
        table_cell_name(&t, 1, doc->scenes[s].name);
        table_cell(&t, 2, "%u", doc->scenes[s].node_count);
        table_cell(&t, 3, "%u", counts[s]);
        table_cell(&t, 4, "%s", doc->scene >= 0 && (uint32_t)doc->scene == s ? "yes" : "");
    }
    int ok = table_print(&t, "No scenes found.");
    table_free(&t);
    return ok;
}

static void print_sanitized(ga_string text) {
    for (size_t i = 0; i < text.length; i++) {
        unsigned char c = (unsigned char)text.data[i];
        putchar(c < 0x20 || c == 0x7f ? '?' : (int)c);
    }
}

/* Prints " (mesh 0, skin 0, matrix)" for what the node has; nothing when it has none. */
static void print_node_details(const ga_node* node) {
    char details[64] = "";
    size_t used = 0;
    if (node->mesh >= 0) used += (size_t)snprintf(details + used, sizeof details - used, ", mesh %d", (int)node->mesh);
    if (node->skin >= 0) used += (size_t)snprintf(details + used, sizeof details - used, ", skin %d", (int)node->skin);
    if (node->has_matrix) used += (size_t)snprintf(details + used, sizeof details - used, ", matrix");
    if (used) printf(" (%s)", details + 2);
}

/* "  #3 name (mesh 0, skin 0, matrix)", indented two spaces per level up to MAX_TREE_INDENT. */
static void print_tree_line(const ga_document* doc, const tree_entry* entry) {
    const ga_node* node = &doc->nodes[entry->node];
    uint32_t indent = entry->depth < MAX_TREE_INDENT ? entry->depth : MAX_TREE_INDENT;
    print_padding(2 + 2 * (size_t)indent);
    if (entry->depth > MAX_TREE_INDENT) printf("[depth %u] ", entry->depth);
    printf("#%u", entry->node);
    if (node->name.length) {
        putchar(' ');
        print_sanitized(node->name);
    }
    print_node_details(node);
    putchar('\n');
}

static void print_scene_tree(tree_walk* walk, uint32_t index) {
    const ga_scene* scene = &walk->doc->scenes[index];
    printf("\nscene %u", index);
    if (scene->name.length) {
        fputs(" \"", stdout);
        print_sanitized(scene->name);
        putchar('"');
    }
    printf(":%s\n", scene->node_count ? "" : " no nodes");
    tree_entry entry;
    tree_begin(walk, index);
    while (tree_next(walk, &entry)) print_tree_line(walk->doc, &entry);
}

static int print_scenes(const ga_document* doc) {
    tree_walk walk;
    memset(&walk, 0, sizeof walk);
    uint32_t* counts = calloc(doc->scene_count ? doc->scene_count : 1, sizeof *counts);
    int ok = counts && tree_walk_init(&walk, doc);
    if (ok) {
        count_scene_nodes(&walk, counts);
        ok = print_scene_table(doc, counts);
        for (uint32_t s = 0; ok && s < doc->scene_count; s++) print_scene_tree(&walk, s);
        uint32_t outside = count_outside(&walk);
        if (ok && outside) printf("\n%u node%s not in any scene.\n", outside, outside == 1 ? " is" : "s are");
    }
    tree_walk_free(&walk);
    free(counts);
    return ok;
}

static void mesh_weights_cell(table* t, size_t column, const ga_mesh* mesh) {
    if (!mesh->weights || mesh->weights_count == 0) {
        table_cell(t, column, "-");
        return;
    }
    char text[160] = "";
    size_t used = 0;
    uint32_t shown = mesh->weights_count < MAX_WEIGHTS_SHOWN ? mesh->weights_count : MAX_WEIGHTS_SHOWN;
    for (uint32_t i = 0; i < shown; i++) {
        int n = snprintf(text + used, sizeof text - used, "%s%g", i ? ", " : "", (double)mesh->weights[i]);
        if (n < 0 || (size_t)n >= sizeof text - used) break;
        used += (size_t)n;
    }
    if (shown < mesh->weights_count) table_cell(t, column, "%s, ... (%u)", text, mesh->weights_count);
    else table_cell(t, column, "%s", text);
}

static int print_meshes(const ga_document* doc) {
    static const char* const headers[] = {"#", "name", "primitives", "morphTargets", "skinned", "weights"};
    table t;
    table_init(&t, 6, headers, "rlrrll");
    for (uint32_t m = 0; m < doc->mesh_count; m++) {
        const ga_mesh* mesh = &doc->meshes[m];
        table_add_row(&t);
        table_cell(&t, 0, "%u", m);
        table_cell_name(&t, 1, mesh->name);
        table_cell(&t, 2, "%u", mesh->primitive_count);
        table_cell(&t, 3, "%u", mesh->target_count);
        table_cell(&t, 4, "%s", mesh->has_joints ? "yes" : "no");
        mesh_weights_cell(&t, 5, mesh);
    }
    int ok = table_print(&t, "No meshes found.");
    table_free(&t);
    return ok;
}

static int print_skins(const ga_document* doc) {
    static const char* const headers[] = {"#", "name", "joints", "skeleton", "inverseBindMatrices"};
    table t;
    table_init(&t, 5, headers, "rlrrl");
    for (uint32_t s = 0; s < doc->skin_count; s++) {
        const ga_skin* skin = &doc->skins[s];
        table_add_row(&t);
        table_cell(&t, 0, "%u", s);
        table_cell_name(&t, 1, skin->name);
        table_cell(&t, 2, "%u", skin->joint_count);
        table_cell_index(&t, 3, skin->skeleton);
        if (skin->inverse_bind_matrices >= 0) table_cell(&t, 4, "accessor %d", (int)skin->inverse_bind_matrices);
        else table_cell(&t, 4, "identity");
    }
    int ok = table_print(&t, "No skins found.");
    table_free(&t);
    return ok;
}

static void animation_row(table* t, const ga_document* doc, uint32_t a, const animation_stats* stats) {
    const ga_animation* animation = &doc->animations[a];
    table_add_row(t);
    table_cell(t, 0, "%u", a);
    table_cell_name(t, 1, animation->name);
    table_cell(t, 2, "%u", animation->channel_count);
    table_cell(t, 3, "%u", animation->sampler_count);
    table_cell(t, 4, "%g", stats->duration);
    table_cell(t, 5, "%llu", (unsigned long long)stats->keys);
    table_cell_mask(t, 6, stats->interpolations, INTERPOLATION_COUNT, interpolation_label);
    table_cell_mask(t, 7, stats->paths, PATH_COUNT, path_label);
    table_cell_mask(t, 8, stats->output_types, TYPE_LABEL_COUNT, type_label);
    table_cell_bytes(t, 9, stats->bytes);
}

static int print_animations(const ga_document* doc, const animation_stats* stats) {
    static const char* const headers[] = {"#",     "name",           "channels", "samplers", "duration¹",
                                          "keys²", "interpolations", "paths",    "outputs",  "size³"};
    table t;
    table_init(&t, 10, headers, "rlrrrrlllr");
    for (uint32_t a = 0; a < doc->animation_count; a++) animation_row(&t, doc, a, &stats[a]);
    int ok = table_print(&t, "No animations found.");
    if (ok && t.rows > 0)
        fputs("\n¹ seconds: the largest input (key time) max over the channels\n"
              "² sum of the samplers' key counts\n"
              "³ stored bytes of the input and output accessors (each accessor counted once)\n",
              stdout);
    table_free(&t);
    return ok;
}

/* ---- KHR_animation_pointer channels ---------------------------------------------------------- */

static uint32_t pointer_channel_count(const ga_document* doc) {
    uint32_t count = 0;
    for (uint32_t a = 0; a < doc->animation_count; a++)
        for (uint32_t c = 0; c < doc->animations[a].channel_count; c++)
            count += doc->animations[a].channels[c].path == GA_PATH_POINTER;
    return count;
}

/* The interpolation of a channel's sampler, "-" when the sampler index is invalid. */
static const char* channel_interpolation(const ga_animation* animation, const ga_animation_channel* channel) {
    const ga_animation_sampler* sampler = find_sampler(animation, channel->sampler);
    return sampler ? ga_interpolation_name(sampler->interpolation) : "-";
}

static int print_pointer_channels(const ga_document* doc) {
    static const char* const headers[] = {"anim",  "chan", "pointer", "status",           "object",
                                          "index", "type", "interp",  "property / reason"};
    table t;
    table_init(&t, 9, headers, "rrllrrlll");
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        const ga_animation* animation = &doc->animations[a];
        for (uint32_t c = 0; c < animation->channel_count; c++) {
            const ga_animation_channel* channel = &animation->channels[c];
            if (channel->path != GA_PATH_POINTER) continue;
            ga_pointer_target target;
            ga_document_resolve_pointer(doc, channel->pointer.data, channel->pointer.length, &target);
            table_add_row(&t);
            table_cell(&t, 0, "%u", a);
            table_cell(&t, 1, "%u", c);
            table_cell_name(&t, 2, channel->pointer);
            table_cell(&t, 3, "%s", ga_pointer_status_name(target.status));
            table_cell(&t, 4, "%s", target.object[0] ? target.object : "-");
            table_cell_index(&t, 5, target.index);
            if (strcmp(target.type, "float[]") == 0) table_cell(&t, 6, "float[%u]", target.components);
            else table_cell(&t, 6, "%s", target.type[0] ? target.type : "-");
            table_cell(&t, 7, "%s", channel_interpolation(animation, channel));
            if (target.reason[0]) table_cell(&t, 8, "%s", target.reason);
            else table_cell(&t, 8, "%s", target.property[0] ? target.property : "-");
        }
    }
    int ok = table_print(&t, "No KHR_animation_pointer channels.");
    table_free(&t);
    return ok;
}

static int print_tables(const ga_document* doc, const animation_stats* stats) {
    int color = cli_use_color(stdout);
    print_heading("OVERVIEW", color, 1);
    if (!print_overview(doc)) return 0;
    print_heading("SCENES", color, 0);
    if (!print_scenes(doc)) return 0;
    print_heading("MESHES", color, 0);
    if (!print_meshes(doc)) return 0;
    print_heading("SKINS", color, 0);
    if (!print_skins(doc)) return 0;
    print_heading("ANIMATIONS", color, 0);
    if (!print_animations(doc, stats)) return 0;
    if (pointer_channel_count(doc) == 0) return 1;
    print_heading("POINTER CHANNELS", color, 0);
    return print_pointer_channels(doc);
}

/* ================================================================================================
 * JSON
 * ============================================================================================== */

static void json_gstring(ga_string s) { cli_json_string(stdout, s.data, s.length); }

static void json_cstring(const char* s) { cli_json_string(stdout, s, strlen(s)); }

/* An index, -1 when absent (as `gltfanim sample` prints a root's parent). */
static void json_index(int32_t index) { printf("%d", index >= 0 ? (int)index : -1); }

static void json_string_array(const ga_string* strings, uint32_t count) {
    putchar('[');
    for (uint32_t i = 0; i < count; i++) {
        if (i) putchar(',');
        json_gstring(strings[i]);
    }
    putchar(']');
}

static void json_mask(unsigned mask, unsigned bits, const char* (*label)(unsigned)) {
    int first = 1;
    putchar('[');
    for (unsigned bit = 0; bit < bits; bit++) {
        if (!(mask & (1u << bit))) continue;
        if (!first) putchar(',');
        json_cstring(label(bit));
        first = 0;
    }
    putchar(']');
}

static void json_u32_array(const uint32_t* values, uint32_t count) {
    putchar('[');
    for (uint32_t i = 0; i < count; i++) printf(i ? ",%u" : "%u", values[i]);
    putchar(']');
}

static void json_overview(const ga_document* doc) {
    fputs("  \"overview\": {\"version\": ", stdout);
    json_gstring(doc->asset.version);
    fputs(", \"minVersion\": ", stdout);
    json_gstring(doc->asset.min_version);
    fputs(", \"generator\": ", stdout);
    json_gstring(doc->asset.generator);
    fputs(", \"copyright\": ", stdout);
    json_gstring(doc->asset.copyright);
    printf(", \"kind\": \"%s\", \"jsonBytes\": %llu, \"binaryBytes\": %llu", doc->is_glb ? "glb" : "gltf",
           (unsigned long long)doc->json_bytes, (unsigned long long)doc->binary_bytes);
    fputs(", \"defaultScene\": ", stdout);
    json_index(doc->scene);
    printf(", \"sceneCount\": %u, \"nodeCount\": %u, \"meshCount\": %u, \"skinCount\": %u"
           ", \"accessorCount\": %u, \"animationCount\": %u, \"materialCount\": %u, \"cameraCount\": %u"
           ", \"lightCount\": %u",
           doc->scene_count, doc->node_count, doc->mesh_count, doc->skin_count, doc->accessor_count,
           doc->animation_count, doc->material_count, doc->camera_count, doc->light_count);
    fputs(", \"extensionsUsed\": ", stdout);
    json_string_array(doc->extensions_used, doc->extensions_used_count);
    fputs(", \"extensionsRequired\": ", stdout);
    json_string_array(doc->extensions_required, doc->extensions_required_count);
    fputs("},\n", stdout);
}

static void json_list_end(uint32_t i, uint32_t count) { fputs(i + 1 < count ? ",\n" : "\n", stdout); }

static void json_list_begin(const char* key, uint32_t count) { printf("  \"%s\": [%s", key, count ? "\n" : ""); }

static void json_scenes(const ga_document* doc, const uint32_t* counts) {
    json_list_begin("scenes", doc->scene_count);
    for (uint32_t s = 0; s < doc->scene_count; s++) {
        const ga_scene* scene = &doc->scenes[s];
        printf("    {\"index\": %u, \"name\": ", s);
        json_gstring(scene->name);
        fputs(", \"roots\": ", stdout);
        json_u32_array(scene->nodes, scene->node_count);
        printf(", \"nodeCount\": %u}", counts[s]);
        json_list_end(s, doc->scene_count);
    }
    fputs(doc->scene_count ? "  ],\n" : "],\n", stdout);
}

static void json_nodes(const ga_document* doc, const uint8_t* in_scene) {
    json_list_begin("nodes", doc->node_count);
    for (uint32_t n = 0; n < doc->node_count; n++) {
        const ga_node* node = &doc->nodes[n];
        printf("    {\"index\": %u, \"name\": ", n);
        json_gstring(node->name);
        fputs(", \"parent\": ", stdout);
        json_index(node->parent);
        fputs(", \"children\": ", stdout);
        json_u32_array(node->children, node->children_count);
        fputs(", \"mesh\": ", stdout);
        json_index(node->mesh);
        fputs(", \"skin\": ", stdout);
        json_index(node->skin);
        printf(", \"hasMatrix\": %s, \"inScene\": %s}", node->has_matrix ? "true" : "false",
               in_scene[n] ? "true" : "false");
        json_list_end(n, doc->node_count);
    }
    fputs(doc->node_count ? "  ],\n" : "],\n", stdout);
}

static void json_meshes(const ga_document* doc) {
    json_list_begin("meshes", doc->mesh_count);
    for (uint32_t m = 0; m < doc->mesh_count; m++) {
        const ga_mesh* mesh = &doc->meshes[m];
        printf("    {\"index\": %u, \"name\": ", m);
        json_gstring(mesh->name);
        printf(", \"primitives\": %u, \"morphTargets\": %u, \"skinned\": %s, \"weights\": [", mesh->primitive_count,
               mesh->target_count, mesh->has_joints ? "true" : "false");
        for (uint32_t w = 0; mesh->weights && w < mesh->weights_count; w++) {
            if (w) putchar(',');
            cli_json_float(stdout, mesh->weights[w]);
        }
        fputs("]}", stdout);
        json_list_end(m, doc->mesh_count);
    }
    fputs(doc->mesh_count ? "  ],\n" : "],\n", stdout);
}

static void json_skins(const ga_document* doc) {
    json_list_begin("skins", doc->skin_count);
    for (uint32_t s = 0; s < doc->skin_count; s++) {
        const ga_skin* skin = &doc->skins[s];
        printf("    {\"index\": %u, \"name\": ", s);
        json_gstring(skin->name);
        printf(", \"jointCount\": %u, \"joints\": ", skin->joint_count);
        json_u32_array(skin->joints, skin->joint_count);
        fputs(", \"skeleton\": ", stdout);
        json_index(skin->skeleton);
        fputs(", \"inverseBindMatrices\": ", stdout);
        json_index(skin->inverse_bind_matrices);
        putchar('}');
        json_list_end(s, doc->skin_count);
    }
    fputs(doc->skin_count ? "  ],\n" : "],\n", stdout);
}

static void json_animation(const ga_document* doc, uint32_t a, const animation_stats* stats) {
    const ga_animation* animation = &doc->animations[a];
    printf("    {\"index\": %u, \"name\": ", a);
    json_gstring(animation->name);
    printf(", \"channels\": %u, \"samplers\": %u, \"duration\": ", animation->channel_count, animation->sampler_count);
    cli_json_float(stdout, stats->duration);
    printf(", \"keys\": %llu", (unsigned long long)stats->keys);
    fputs(", \"interpolations\": ", stdout);
    json_mask(stats->interpolations, INTERPOLATION_COUNT, interpolation_label);
    fputs(", \"paths\": ", stdout);
    json_mask(stats->paths, PATH_COUNT, path_label);
    fputs(", \"outputTypes\": ", stdout);
    json_mask(stats->output_types, TYPE_LABEL_COUNT, type_label);
    printf(", \"bytes\": %llu}", (unsigned long long)stats->bytes);
}

static void json_animations(const ga_document* doc, const animation_stats* stats) {
    json_list_begin("animations", doc->animation_count);
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        json_animation(doc, a, &stats[a]);
        json_list_end(a, doc->animation_count);
    }
    fputs(doc->animation_count ? "  ],\n" : "],\n", stdout);
}

static void json_pointer_channel(const ga_document* doc, uint32_t a, uint32_t c) {
    const ga_animation* animation = &doc->animations[a];
    const ga_animation_channel* channel = &animation->channels[c];
    ga_pointer_target target;
    ga_document_resolve_pointer(doc, channel->pointer.data, channel->pointer.length, &target);
    printf("    {\"animation\": %u, \"channel\": %u, \"pointer\": ", a, c);
    json_gstring(channel->pointer);
    fputs(", \"status\": ", stdout);
    json_cstring(ga_pointer_status_name(target.status));
    fputs(", \"object\": ", stdout);
    json_cstring(target.object);
    fputs(", \"index\": ", stdout);
    json_index(target.index);
    printf(", \"element\": %d, \"property\": ", (int)target.element);
    json_cstring(target.property);
    fputs(", \"type\": ", stdout);
    json_cstring(target.type);
    printf(", \"components\": %u, \"interpolation\": ", target.components);
    json_cstring(channel_interpolation(animation, channel));
    fputs(", \"reason\": ", stdout);
    json_cstring(target.reason);
    putchar('}');
}

static void json_pointer_channels(const ga_document* doc) {
    uint32_t count = pointer_channel_count(doc), written = 0;
    json_list_begin("pointerChannels", count);
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        for (uint32_t c = 0; c < doc->animations[a].channel_count; c++) {
            if (doc->animations[a].channels[c].path != GA_PATH_POINTER) continue;
            json_pointer_channel(doc, a, c);
            json_list_end(written++, count);
        }
    }
    fputs(count ? "  ]\n" : "]\n", stdout);
}

static int print_json(const ga_document* doc, const char* path, const animation_stats* stats) {
    tree_walk walk;
    memset(&walk, 0, sizeof walk);
    uint32_t* counts = calloc(doc->scene_count ? doc->scene_count : 1, sizeof *counts);
    int ok = counts && tree_walk_init(&walk, doc);
    if (ok) {
        count_scene_nodes(&walk, counts);
        printf("{\n  \"generator\": \"gltfanim %s\",\n  \"file\": ", ga_version());
        json_cstring(path);
        fputs(",\n", stdout);
        json_overview(doc);
        json_scenes(doc, counts);
        json_nodes(doc, walk.in_scene);
        json_meshes(doc);
        json_skins(doc);
        json_animations(doc, stats);
        json_pointer_channels(doc);
        fputs("}\n", stdout);
    }
    tree_walk_free(&walk);
    free(counts);
    return ok;
}

/* ================================================================================================
 * Entry point
 * ============================================================================================== */

static int describe(const ga_document* doc, const inspect_options* options) {
    animation_stats* stats = compute_all_stats(doc);
    int ok = stats != NULL;
    if (ok) ok = options->format == FORMAT_JSON ? print_json(doc, options->path, stats) : print_tables(doc, stats);
    free(stats);
    if (ok) return CLI_OK;
    fprintf(stderr, "gltfanim %s: out of memory\n", verb);
    return CLI_INVALID_INPUT;
}

int cli_inspect(int argc, char** argv) {
    inspect_options options = {NULL, FORMAT_TABLE, NULL, 0};
    int code = parse_arguments(argc, argv, &options);
    if (code >= 0) return code;

    ga_load_options load_options;
    memset(&load_options, 0, sizeof load_options);
    load_options.skip_validation = 1; /* describe what is there; `validate` judges it */
    ga_document* doc = NULL;
    code = cli_load(options.path, &load_options, !options.quiet, &doc);
    cli_output output;
    if (code == CLI_OK) code = cli_output_begin(verb, options.output, &output);
    if (code == CLI_OK) {
        code = describe(doc, &options);
        code = cli_output_end(verb, &output, code);
    }
    ga_document_free(doc);
    return code;
}
