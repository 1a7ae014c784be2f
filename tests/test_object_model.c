/* The target table (model/target.c) against the specs' pointer tables, read at run time:
 * ../shared/spec/ObjectModel.adoc and every ../shared/spec/extensions/NAME/README.md that lists
 * pointers. Every template there must be a row with the same type, the same read-only-ness and the
 * spec section as its source; every row must be in a spec table or be flagged
 * GA_TEMPLATE_NOT_IN_OBJECT_MODEL with a justified source. Exits 77 (ctest SKIP_RETURN_CODE, see
 * TS_EXIT_SKIPPED) when the spec is absent. */
#include "test_support.h"

#include "core/internal.h"
#include "model/target.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_ENTRIES = 512, MAX_TEXT = 192, MAX_PATH_TEXT = 1400 };

typedef struct spec_entry {
    char pointer[MAX_TEXT];
    char type[32];            /* "float4", "float[]", ... */
    char section[64];         /* "core", "KHR_texture_transform", ... */
    char file[MAX_PATH_TEXT]; /* where it is listed */
    bool read_only;
} spec_entry;

typedef struct spec_list {
    spec_entry items[MAX_ENTRIES];
    uint32_t count;
} spec_list;

static spec_list g_spec; /* large: static, filled once by main */

static char g_spec_dir[1024];

/* Copies the text between the next two backticks of `*cursor` into out; false when there are none. */
static bool next_backticked(const char** cursor, char* out, size_t capacity) {
    const char* open = strchr(*cursor, '`');
    if (!open) return false;
    const char* close = strchr(open + 1, '`');
    if (!close || (size_t)(close - open - 1) >= capacity) return false;
    memcpy(out, open + 1, (size_t)(close - open - 1));
    out[close - open - 1] = 0;
    *cursor = close + 1;
    return true;
}

/* Pointer table rows ("| `/pointer` | `type` |...") of one file. AsciiDoc sections ("= Core
 * Pointers", "== KHR_lights_punctual") name the source in ObjectModel.adoc; a README's rows belong
 * to its extension. A table whose header has a Comment column lists read-only pointers (the
 * Object Model's convention, checked by the counts in the report). */
static void parse_tables(const char* path, const char* fixed_section, spec_list* list) {
    size_t size = 0;
    char* text = ts_read_file(path, &size);
    if (!text) fail_msg("cannot read %s", path);
    char* copy = realloc(text, size + 1);
    assert_non_null(copy);
    text = copy;
    text[size] = 0;
    char section[64];
    snprintf(section, sizeof section, "%s", fixed_section ? fixed_section : "");
    bool read_only = false;
    for (char* line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        if (!fixed_section && strncmp(line, "= Core Pointers", 15) == 0) snprintf(section, sizeof section, "core");
        if (!fixed_section && strncmp(line, "== ", 3) == 0) {
            snprintf(section, sizeof section, "%s", line + 3);
            section[strcspn(section, " \r")] = 0;
        }
        const char* p = line;
        while (*p == ' ') p++;
        if (*p != '|') continue;
        p++;
        while (*p == ' ') p++;
        if (strncmp(p, "Pointer", 7) == 0) {
            read_only = strstr(p, "Comment") != NULL;
            continue;
        }
        if (strncmp(p, "`/", 2) != 0) continue;
        assert_true(list->count < MAX_ENTRIES);
        spec_entry* e = &list->items[list->count];
        memset(e, 0, sizeof *e);
        const char* cursor = p;
        if (!next_backticked(&cursor, e->pointer, sizeof e->pointer) ||
            !next_backticked(&cursor, e->type, sizeof e->type))
            fail_msg("%s: cannot read the pointer row '%s'", path, line);
        if (section[0] == 0) fail_msg("%s: pointer %s outside a section", path, e->pointer);
        snprintf(e->section, sizeof e->section, "%s", section);
        snprintf(e->file, sizeof e->file, "%s", path);
        e->read_only = read_only;
        list->count++;
    }
    free(text);
}

static int compare_names(const void* a, const void* b) { return strcmp((const char*)a, (const char*)b); }

static void collect_spec(spec_list* list) {
    char path[MAX_PATH_TEXT];
    snprintf(path, sizeof path, "%s/ObjectModel.adoc", g_spec_dir);
    parse_tables(path, NULL, list);
    snprintf(path, sizeof path, "%s/extensions", g_spec_dir);
    DIR* dir = opendir(path);
    if (!dir) fail_msg("cannot open %s", path);
    /* sorted for a stable report */
    char names[64][256];
    uint32_t count = 0;
    for (struct dirent* d = readdir(dir); d; d = readdir(dir)) {
        if (d->d_name[0] == '.' || count == 64) continue;
        snprintf(names[count++], sizeof names[0], "%s", d->d_name);
    }
    closedir(dir);
    qsort(names, count, sizeof names[0], compare_names);
    for (uint32_t i = 0; i < count; i++) {
        snprintf(path, sizeof path, "%s/extensions/%.255s/README.md", g_spec_dir, names[i]);
        FILE* f = fopen(path, "rb");
        if (!f) continue;
        fclose(f);
        parse_tables(path, names[i], list);
    }
}

/* The spec type's name for a row: float4 for quaternions (the Object Model has no quaternion type). */
static const char* spec_type_name(ga_value_type type) {
    switch (type) {
    case GA_VALUE_TYPE_FLOAT: return "float";
    case GA_VALUE_TYPE_FLOAT2: return "float2";
    case GA_VALUE_TYPE_FLOAT3: return "float3";
    case GA_VALUE_TYPE_FLOAT4:
    case GA_VALUE_TYPE_QUATERNION: return "float4";
    case GA_VALUE_TYPE_INT: return "int";
    case GA_VALUE_TYPE_BOOL: return "bool";
    case GA_VALUE_TYPE_FLOAT_ARRAY: return "float[]";
    case GA_VALUE_TYPE_FLOAT4X4: return "float4x4";
    default: return "?";
    }
}

static const spec_entry* find_entry(const spec_list* list, const char* pointer) {
    for (uint32_t i = 0; i < list->count; i++)
        if (strcmp(list->items[i].pointer, pointer) == 0) return &list->items[i];
    return NULL;
}

static const ga_target_template* find_row(const char* pointer) {
    uint32_t count = 0;
    const ga_target_template* rows = ga__target_templates(&count);
    for (uint32_t i = 0; i < count; i++)
        if (strcmp(rows[i].pointer, pointer) == 0) return &rows[i];
    return NULL;
}

static int read_spec(void** state) {
    (void)state;
    collect_spec(&g_spec);
    return 0;
}

/* The parsing found the tables (a broken parser must not pass by finding nothing). */
static void test_spec_tables_parsed(void** state) {
    (void)state;
    uint32_t mutable_core = 0, read_only = 0;
    for (uint32_t i = 0; i < g_spec.count; i++) {
        if (g_spec.items[i].read_only)
            read_only++;
        else if (strcmp(g_spec.items[i].section, "core") == 0)
            mutable_core++;
        if (find_entry(&g_spec, g_spec.items[i].pointer) != &g_spec.items[i])
            fail_msg("%s listed twice", g_spec.items[i].pointer);
    }
    assert_true(g_spec.count >= 100);
    assert_int_equal(mutable_core, 20); /* the Core Pointers table */
    assert_true(read_only >= 25);
    assert_non_null(find_entry(&g_spec, "/nodes/{}/extensions/KHR_node_visibility/visible"));
}

/* Every spec template is a row with the spec's type, read-only-ness and section. */
static void test_spec_templates_in_table(void** state) {
    (void)state;
    uint32_t missing = 0;
    for (uint32_t i = 0; i < g_spec.count; i++) {
        const spec_entry* e = &g_spec.items[i];
        const ga_target_template* row = find_row(e->pointer);
        if (!row) {
            print_message("missing: %s (%s, %s)\n", e->pointer, e->type, e->file);
            missing++;
            continue;
        }
        if (strcmp(spec_type_name(row->value_type), e->type) != 0)
            fail_msg("%s: type %s, the spec says %s", e->pointer, spec_type_name(row->value_type), e->type);
        /* a quaternion (slerp) only where the classic path is rotation */
        if (row->value_type == GA_VALUE_TYPE_QUATERNION) assert_int_equal(row->path, GA_PATH_ROTATION);
        if (((row->flags & GA_TEMPLATE_READ_ONLY) != 0) != e->read_only)
            fail_msg("%s: read-only %d, the spec says %d", e->pointer, (row->flags & GA_TEMPLATE_READ_ONLY) != 0,
                     e->read_only);
        if (strcmp(row->source, e->section) != 0)
            fail_msg("%s: source %s, the spec lists it under %s", e->pointer, row->source, e->section);
        if (row->flags & GA_TEMPLATE_NOT_IN_OBJECT_MODEL) fail_msg("%s: flagged not in the spec", e->pointer);
    }
    assert_int_equal(missing, 0);
}

/* Rows beyond the spec tables and why they are there. Each must be flagged; its source is an
 * extension spec whose README documents the property (backticked), or one of the known extras. */
static const struct {
    const char* pointer;
    const char* why;
} known_extras[] = {
    { "/meshes/{}/weights", "glTF-Validator resolves it; UnityGLTF assets in the corpus animate it" },
    { "/meshes/{}/weights/{}", "its elements" },
};

static bool readme_documents(const char* extension, const char* property) {
    char path[MAX_PATH_TEXT];
    snprintf(path, sizeof path, "%s/extensions/%.200s/README.md", g_spec_dir, extension);
    size_t size = 0;
    char* text = ts_read_file(path, &size);
    if (!text) return false;
    char needle[96];
    snprintf(needle, sizeof needle, "`%s`", property);
    bool found = false;
    for (size_t i = 0; !found && i + strlen(needle) <= size; i++) found = memcmp(text + i, needle, strlen(needle)) == 0;
    free(text);
    return found;
}

static void test_table_rows_in_spec(void** state) {
    (void)state;
    uint32_t count = 0, in_spec = 0, extras = 0, animatable = 0, read_only = 0;
    const ga_target_template* rows = ga__target_templates(&count);
    for (uint32_t i = 0; i < count; i++) {
        const ga_target_template* row = &rows[i];
        if (row->flags & GA_TEMPLATE_READ_ONLY)
            read_only++;
        else
            animatable++;
        if (find_entry(&g_spec, row->pointer)) {
            in_spec++;
            continue;
        }
        extras++;
        if (!(row->flags & GA_TEMPLATE_NOT_IN_OBJECT_MODEL)) fail_msg("%s is in no spec table", row->pointer);
        const char* property = strrchr(row->pointer, '/') + 1;
        bool known = false;
        for (size_t k = 0; k < sizeof known_extras / sizeof known_extras[0]; k++)
            known = known || strcmp(known_extras[k].pointer, row->pointer) == 0;
        if (!known && !readme_documents(row->source, property))
            fail_msg("%s: its source %s does not document `%s`", row->pointer, row->source, property);
    }
    uint32_t spec_read_only = 0;
    for (uint32_t i = 0; i < g_spec.count; i++) spec_read_only += g_spec.items[i].read_only;
    print_message("coverage: %u templates in the spec tables (%u mutable, %u read-only); %u rows in the table "
                  "(%u animatable, %u read-only): %u from the spec, %u extras (flagged, listed below); 0 absent\n",
                  g_spec.count, g_spec.count - spec_read_only, spec_read_only, count, animatable, read_only, in_spec,
                  extras);
    for (uint32_t i = 0; i < count; i++)
        if (rows[i].flags & GA_TEMPLATE_NOT_IN_OBJECT_MODEL)
            print_message("  extra: %s (%s)\n", rows[i].pointer, rows[i].source);
    assert_int_equal(in_spec, g_spec.count);
}

int main(void) {
    snprintf(g_spec_dir, sizeof g_spec_dir, "%s/../spec", ts_corpus_dir());
    char path[4200];
    snprintf(path, sizeof path, "%s/ObjectModel.adoc", g_spec_dir);
    FILE* f = fopen(path, "rb");
    if (!f) {
        printf("SKIP: %s not found (GA_CORPUS_DIR/../spec)\n", path);
        return TS_EXIT_SKIPPED;
    }
    fclose(f);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_tables_parsed),
        cmocka_unit_test(test_spec_templates_in_table),
        cmocka_unit_test(test_table_rows_in_spec),
    };
    return cmocka_run_group_tests(tests, read_spec, NULL);
}
