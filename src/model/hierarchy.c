/* Node hierarchy: parents from children, loop and scene-root checks, parent-first node order.
 * Everything is iterative and O(nodes + children): deep chains must not recurse or go quadratic. */
#include "core/internal.h"

/* Temporary per-node arrays in one block from the document's allocator (not kept in the arena):
 * 9 bytes per node, since page faults dominate for huge node counts. */
typedef struct ga_hierarchy_scratch {
    ga_allocator allocator;
    void* block;
    int32_t* parent;      /* compact copy of the parents: the node structs are large and cache-cold */
    uint32_t* walk;       /* loop search: 0 = unvisited, else 1 + the node the walk started from;
                           * ordering: reset to 0 when a node is pushed */
    uint8_t* on_loop;     /* 1 for nodes on a parent cycle */
} ga_hierarchy_scratch;

static bool ga__scratch_alloc(ga_hierarchy_scratch* scratch, const ga_arena* arena, uint32_t count)
{
    uint8_t* bytes;
    scratch->allocator = ga__allocator_or_default(&arena->allocator);
    scratch->block = ga__alloc_array(&scratch->allocator, count, 2 * sizeof(uint32_t) + 1);
    if (!scratch->block) return false;
    bytes = scratch->block;
    scratch->parent = (int32_t*)(void*)bytes;
    scratch->walk = (uint32_t*)(void*)(bytes + (size_t)count * sizeof(int32_t));
    scratch->on_loop = bytes + (size_t)count * 2 * sizeof(uint32_t);
    memset(scratch->walk, 0, (size_t)count * (sizeof(uint32_t) + 1));
    return true;
}

/* Like the Khronos validator, a later parent overrides an earlier one (and is reported), so the
 * loop report matches its output. A child listed twice by the same parent is reported the same way. */
static uint32_t ga__assign_parents(const ga_node* nodes, uint32_t count, int32_t* parents, ga_diag_sink* sink)
{
    uint32_t errors = 0;
    ga_ptr p;
    memset(parents, 0xff, (size_t)count * sizeof(int32_t));  /* all -1 */
    for (uint32_t parent = 0; parent < count; parent++) {
        const ga_node* node = &nodes[parent];
        for (uint32_t k = 0; k < node->children_count; k++) {
            uint32_t child = node->children[k];
            if (child >= count) continue;  /* unresolved: reported by the parser */
            if (parents[child] != -1) {
                ga__ptr_set(&p, "/nodes/%u/children/%u", parent, k);
                ga__report(sink, GA_SEVERITY_ERROR, "NODE_PARENT_OVERRIDE", p.text,
                           "Value overrides parent of node %u.", child);
                errors++;
            }
            parents[child] = (int32_t)parent;
        }
    }
    return errors;
}

static void ga__store_parents(ga_node* nodes, uint32_t count, const int32_t* parents)
{
    for (uint32_t i = 0; i < count; i++) nodes[i].parent = parents[i];
}

/* Every node has at most one parent, so the parent links form a functional graph: each walk up
 * stops at a root, at a node some earlier walk already settled, or at a node of its own walk,
 * which closes a cycle. Each node is walked once: O(n). */
static void ga__mark_loops(uint32_t count, ga_hierarchy_scratch* scratch)
{
    for (uint32_t start = 0; start < count; start++) {
        uint32_t stamp = start + 1u;
        int32_t v = (int32_t)start;
        while (v >= 0 && scratch->walk[v] == 0) {
            scratch->walk[v] = stamp;
            v = scratch->parent[v];
        }
        if (v < 0 || scratch->walk[v] != stamp) continue;
        int32_t u = v;
        do {
            scratch->on_loop[u] = 1;
            u = scratch->parent[u];
        } while (u != v);
    }
}

static uint32_t ga__report_loops(uint32_t count, const ga_hierarchy_scratch* scratch, ga_diag_sink* sink)
{
    uint32_t errors = 0;
    ga_ptr p;
    for (uint32_t i = 0; i < count; i++) {
        if (!scratch->on_loop[i]) continue;
        ga__ptr_set(&p, "/nodes/%u", i);
        ga__report(sink, GA_SEVERITY_ERROR, "NODE_LOOP", p.text, "Node is a part of a node loop.");
        errors++;
    }
    return errors;
}

static uint32_t ga__check_scene_roots(const ga_document* document, const int32_t* parents, ga_diag_sink* sink)
{
    uint32_t errors = 0;
    ga_ptr p;
    for (uint32_t s = 0; s < document->scene_count; s++) {
        const ga_scene* scene = &document->scenes[s];
        for (uint32_t k = 0; k < scene->node_count; k++) {
            uint32_t node = scene->nodes[k];
            if (node >= document->node_count || parents[node] < 0) continue;
            ga__ptr_set(&p, "/scenes/%u/nodes/%u", s, k);
            ga__report(sink, GA_SEVERITY_ERROR, "SCENE_NON_ROOT_NODE", p.text, "Node %u is not a root node.", node);
            errors++;
        }
    }
    return errors;
}

/* Pre-order output grows from the front of `order`, the explicit DFS stack from its back: a node is
 * either written, on the stack or not reached yet, so the two never meet. */
typedef struct ga_dfs {
    uint32_t* order;
    uint32_t count, written, top;
} ga_dfs;

static void ga__dfs_push(ga_dfs* dfs, uint32_t node) { dfs->order[dfs->count - 1u - dfs->top++] = node; }
static uint32_t ga__dfs_pop(ga_dfs* dfs) { return dfs->order[dfs->count - 1u - --dfs->top]; }

/* Pushes the children that really have `parent` as parent (the last listing wins), in reverse so
 * that they pop in listed order; walk[] == 0 marks pushed nodes, against a child listed twice. */
static void ga__push_children(const ga_node* nodes, uint32_t parent, ga_hierarchy_scratch* scratch, ga_dfs* dfs)
{
    const ga_node* node = &nodes[parent];
    for (uint32_t k = node->children_count; k-- > 0;) {
        uint32_t child = node->children[k];
        if (child >= dfs->count || scratch->parent[child] != (int32_t)parent || !scratch->walk[child]) continue;
        scratch->walk[child] = 0;
        ga__dfs_push(dfs, child);
    }
}

/* Depth-first pre-order from the roots in ascending index order: every parent precedes its
 * children and subtrees stay contiguous. Nodes on or below a loop are never reached; they are
 * appended in index order so the array stays a permutation (the load fails anyway then).
 * Needs walk[] all non-zero on entry, as mark_loops leaves it. */
static void ga__build_order(const ga_node* nodes, uint32_t count, ga_hierarchy_scratch* scratch, uint32_t* order)
{
    ga_dfs dfs = {order, count, 0, 0};
    for (uint32_t root = 0; root < count; root++) {
        if (scratch->parent[root] >= 0) continue;
        scratch->walk[root] = 0;
        ga__dfs_push(&dfs, root);
        while (dfs.top > 0) {
            uint32_t node = ga__dfs_pop(&dfs);
            order[dfs.written++] = node;
            ga__push_children(nodes, node, scratch, &dfs);
        }
    }
    for (uint32_t i = 0; i < count && dfs.written < count; i++)
        if (scratch->walk[i]) order[dfs.written++] = i;
}

ga_result ga__build_hierarchy(ga_document* document, ga_node* nodes, ga_arena* arena, ga_diag_sink* sink)
{
    uint32_t count = document->node_count;
    uint32_t errors;
    uint32_t* order;
    ga_hierarchy_scratch scratch;
    document->node_order = NULL;
    if (count == 0) return ga__check_scene_roots(document, NULL, sink) ? GA_ERROR_INVALID_GLTF : GA_SUCCESS;
    order = ga__arena_array(arena, count, sizeof(uint32_t));
    if (!order || !ga__scratch_alloc(&scratch, arena, count)) return GA_ERROR_OUT_OF_MEMORY;
    errors = ga__assign_parents(nodes, count, scratch.parent, sink);
    ga__store_parents(nodes, count, scratch.parent);
    errors += ga__check_scene_roots(document, scratch.parent, sink);
    ga__mark_loops(count, &scratch);
    errors += ga__report_loops(count, &scratch, sink);
    ga__build_order(nodes, count, &scratch, order);
    document->node_order = order;
    ga__free(&scratch.allocator, scratch.block);
    return errors ? GA_ERROR_INVALID_GLTF : GA_SUCCESS;
}
