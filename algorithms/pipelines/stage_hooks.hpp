// How a pipeline lets its caller time its stages without algorithms/ touching a clock: the caller
// passes two function pointers and a context; the pipeline calls begin(name) and end() around each
// stage. Names are string literals. Both pointers may be null.
#pragma once

namespace pickline::pipelines {

struct StageHooks {
    void* context = nullptr;
    void (*begin)(void* context, const char* stage) = nullptr;
    void (*end)(void* context) = nullptr;
};

// Calls the hooks around a scope.
class HookedStage {
public:
    HookedStage(const StageHooks& hooks, const char* stage) noexcept : hooks_(hooks) {
        if (hooks_.begin != nullptr) hooks_.begin(hooks_.context, stage);
    }
    ~HookedStage() {
        if (hooks_.end != nullptr) hooks_.end(hooks_.context);
    }
    HookedStage(const HookedStage&) = delete;
    HookedStage& operator=(const HookedStage&) = delete;

private:
    const StageHooks& hooks_;
};

}  // namespace pickline::pipelines
