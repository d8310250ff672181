# Settings of openapi-python-client for clients/python (regenerate with clients/generate-python).
project_name_override: cycletune-client
package_name_override: cycletune_client
# Models are named after their schema in openapi.yaml, never after the route they appear on.
use_path_prefixes_for_title_model_names: false
# The event stream and the YAML contract are not JSON: their calls hand over the raw body
# (`sync_detailed(...).content`) instead of a model. Without this, the generator would parse
# the text of the stream as if it were a JSON object.
content_type_overrides:
  text/event-stream: application/yaml
# Names for the inline schemas of openapi.yaml, in place of the generator's `…Item`, `…Type0`.
class_overrides:
  FleetCellsItem:
    class_name: FleetCell
    module_name: fleet_cell
  IdentificationWarningsItem:
    class_name: IdentificationWarning
    module_name: identification_warning
  PredictionRequestTraceType0:
    class_name: PredictionTrace
    module_name: prediction_trace
  PredictionRequestMeanSquaresType0:
    class_name: PredictionMeanSquares
    module_name: prediction_mean_squares
  ProfileSamplesItem:
    class_name: ProfileSample
    module_name: profile_sample
  ProfileSamplesItemPath:
    class_name: ProfileSamplePath
    module_name: profile_sample_path
  ProfileSolverType0:
    class_name: ProfileSolver
    module_name: profile_solver
  RigidBodyType0:
    class_name: RigidBody
    module_name: rigid_body
post_hooks:
  - "ruff check . --fix-only --extend-select=I --quiet"
  - "ruff format . --quiet"
