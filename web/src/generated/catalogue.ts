// Generated from the core's tables (wasm-core/src/catalogue.rs); do not edit.
// Regenerate: cd wasm-core && UPDATE_GENERATED=1 cargo test --release --test catalogue
export const CATALOGUE = {
  "ablations": [
    {
      "algorithms": [
        "shc",
        "sphc"
      ],
      "name": "acceptEqual",
      "values": [
        "false",
        "true"
      ],
      "what": "hill climbers keep a child as good as the current genome (≥ instead of >)"
    },
    {
      "algorithms": [
        "gga",
        "ep1"
      ],
      "name": "roulette",
      "values": [
        "shifted",
        "raw"
      ],
      "what": "roulette weights are the fitness itself, not shifted by the population minimum"
    },
    {
      "algorithms": [
        "gga",
        "ssga"
      ],
      "name": "reevaluateClones",
      "values": [
        "true",
        "false"
      ],
      "what": "children that are unchanged copies of a parent keep its fitness instead of being evaluated again"
    },
    {
      "algorithms": [
        "rgt",
        "gga",
        "ssga",
        "dga",
        "ep1",
        "ep2",
        "shc",
        "sphc",
        "pga",
        "cmaes",
        "sepcmaes",
        "mapelites"
      ],
      "name": "dontCare",
      "values": [
        "0.75",
        "0.5",
        "0.25"
      ],
      "what": "the probability that a box dimension drawn from the initial distribution (an initial genome, a mutation's re-draw) is don't care"
    }
  ],
  "algorithmParameters": [
    {
      "integer": true,
      "max": 10000.0,
      "min": 1.0,
      "name": "population",
      "unit": ""
    },
    {
      "integer": false,
      "max": 1.0,
      "min": 0.0,
      "name": "mutationRate",
      "unit": ""
    },
    {
      "integer": false,
      "max": 1.0,
      "min": 0.0,
      "name": "crossoverRate",
      "unit": ""
    },
    {
      "integer": true,
      "max": 256.0,
      "min": 1.0,
      "name": "demes",
      "unit": ""
    },
    {
      "integer": false,
      "max": 1.0,
      "min": 0.0,
      "name": "migrationRate",
      "unit": ""
    },
    {
      "integer": true,
      "max": 1000000.0,
      "min": 1.0,
      "name": "migrationInterval",
      "unit": ""
    },
    {
      "integer": true,
      "max": 10000000.0,
      "min": 1.0,
      "name": "reseedInterval",
      "unit": ""
    },
    {
      "integer": false,
      "max": 2.0,
      "min": 1.0,
      "name": "selectionPressure",
      "unit": ""
    },
    {
      "integer": true,
      "max": 1000.0,
      "min": 3.0,
      "name": "gridWidth",
      "unit": ""
    },
    {
      "integer": true,
      "max": 1000.0,
      "min": 3.0,
      "name": "gridHeight",
      "unit": ""
    },
    {
      "integer": false,
      "max": 10.0,
      "min": 1e-9,
      "name": "sigma0",
      "unit": ""
    },
    {
      "integer": true,
      "max": 100000000.0,
      "min": 1.0,
      "name": "initialSamples",
      "unit": ""
    }
  ],
  "algorithms": [
    {
      "id": "rgt",
      "parallelism": "lineages",
      "parameters": []
    },
    {
      "id": "gga",
      "parallelism": "sliced",
      "parameters": [
        "population",
        "mutationRate",
        "crossoverRate"
      ]
    },
    {
      "id": "ssga",
      "parallelism": "whole",
      "parameters": [
        "population",
        "mutationRate",
        "crossoverRate",
        "selectionPressure"
      ]
    },
    {
      "id": "dga",
      "parallelism": "demes",
      "parameters": [
        "population",
        "mutationRate",
        "crossoverRate",
        "demes",
        "migrationRate",
        "migrationInterval",
        "selectionPressure"
      ]
    },
    {
      "id": "ep1",
      "parallelism": "sliced",
      "parameters": [
        "population",
        "mutationRate"
      ]
    },
    {
      "id": "ep2",
      "parallelism": "whole",
      "parameters": [
        "population",
        "mutationRate",
        "selectionPressure"
      ]
    },
    {
      "id": "shc",
      "parallelism": "whole",
      "parameters": [
        "population",
        "mutationRate"
      ]
    },
    {
      "id": "sphc",
      "parallelism": "lineages",
      "parameters": [
        "population",
        "mutationRate",
        "reseedInterval"
      ]
    },
    {
      "id": "pga",
      "parallelism": "sliced",
      "parameters": [
        "mutationRate",
        "crossoverRate",
        "gridWidth",
        "gridHeight"
      ]
    },
    {
      "id": "cmaes",
      "parallelism": "sliced",
      "parameters": [
        "population",
        "sigma0"
      ]
    },
    {
      "id": "sepcmaes",
      "parallelism": "sliced",
      "parameters": [
        "population",
        "sigma0"
      ]
    },
    {
      "id": "mapelites",
      "parallelism": "sliced",
      "parameters": [
        "population",
        "mutationRate",
        "crossoverRate",
        "initialSamples"
      ]
    }
  ],
  "defaultComparison": [
    "RGT",
    "GGA-1",
    "GGA-2",
    "SSGA-1",
    "SSGA-2",
    "DGA-1",
    "DGA-2",
    "DGA-3",
    "DGA-4",
    "EP1-1",
    "EP1-2",
    "EP2-1",
    "EP2-2",
    "SHC",
    "SPHC-1",
    "SPHC-2",
    "SPHC-3",
    "SPHC-4",
    "SPHC-5",
    "CMA-ES"
  ],
  "descriptors": [
    {
      "id": "airtime",
      "max": 5.0,
      "min": 0.0,
      "unit": "s"
    },
    {
      "id": "distance",
      "max": 5.0,
      "min": -5.0,
      "unit": "m"
    },
    {
      "id": "peakHeight",
      "max": 3.0,
      "min": 0.5,
      "unit": "m"
    },
    {
      "id": "contacts",
      "max": 20.0,
      "min": 0.0,
      "unit": ""
    },
    {
      "id": "rotation",
      "max": 2.0,
      "min": -2.0,
      "unit": "turns"
    }
  ],
  "figures": [
    "star-man",
    "lamp",
    "worm",
    "biped",
    "table"
  ],
  "grid": {
    "default": {
      "x": {
        "bins": 20,
        "descriptor": "airtime",
        "max": 5.0,
        "min": 0.0
      },
      "y": {
        "bins": 20,
        "descriptor": "distance",
        "max": 5.0,
        "min": -5.0
      }
    },
    "descriptorCount": 5,
    "eliteHeader": 8,
    "maxBins": 100
  },
  "limits": {
    "maxBudget": 100000000,
    "maxPopulation": 10000,
    "maxRods": 16,
    "maxTerms": 32,
    "rodLength": {
      "max": 100.0,
      "min": 0.01,
      "unit": "m"
    },
    "rodMass": {
      "max": 1000.0,
      "min": 0.01,
      "unit": "kg"
    }
  },
  "physics": {
    "defaults": {
      "alphaMax": 120.0,
      "contactCompliance": 1e-9,
      "contactSweeps": 64,
      "contactTolerance": 1e-6,
      "controlInterval": 0.01,
      "depthGuard": 0.05,
      "dt": 0.0025,
      "duration": 5.0,
      "friction": 1.0,
      "gravity": 9.81,
      "jointPower": 1.0,
      "jointStrength": 0.8,
      "model": "kinematicShape",
      "omegaMax": 10.0,
      "speedGuard": 4.0
    },
    "maxSteps": 10000000,
    "maxTicks": 100000,
    "ranges": [
      {
        "integer": false,
        "max": 0.02,
        "min": 0.00001,
        "name": "dt",
        "unit": "s"
      },
      {
        "integer": false,
        "max": 120.0,
        "min": 0.01,
        "name": "duration",
        "unit": "s"
      },
      {
        "integer": false,
        "max": 1.0,
        "min": 0.00001,
        "name": "controlInterval",
        "unit": "s"
      },
      {
        "integer": false,
        "max": 100.0,
        "min": 0.0,
        "name": "gravity",
        "unit": "m/s²"
      },
      {
        "integer": false,
        "max": 100.0,
        "min": 0.01,
        "name": "omegaMax",
        "unit": "rad/s"
      },
      {
        "integer": false,
        "max": 100000.0,
        "min": 0.1,
        "name": "alphaMax",
        "unit": "rad/s²"
      },
      {
        "integer": false,
        "max": 10.0,
        "min": 0.0,
        "name": "friction",
        "unit": ""
      },
      {
        "integer": false,
        "max": 0.1,
        "min": 1e-12,
        "name": "contactTolerance",
        "unit": ""
      },
      {
        "integer": true,
        "max": 1000.0,
        "min": 1.0,
        "name": "contactSweeps",
        "unit": "sweeps"
      },
      {
        "integer": false,
        "max": 0.001,
        "min": 1e-12,
        "name": "contactCompliance",
        "unit": ""
      },
      {
        "integer": false,
        "max": 10.0,
        "min": 0.0001,
        "name": "depthGuard",
        "unit": "figure extents"
      },
      {
        "integer": false,
        "max": 1000.0,
        "min": 0.001,
        "name": "speedGuard",
        "unit": "characteristic speeds"
      },
      {
        "integer": false,
        "max": 1000.0,
        "min": 0.001,
        "name": "jointStrength",
        "unit": "weight × rod length"
      },
      {
        "integer": false,
        "max": 10000.0,
        "min": 0.001,
        "name": "jointPower",
        "unit": "weight × √(g × rod length)"
      }
    ]
  },
  "physicsVersion": 3,
  "presets": [
    {
      "algorithm": "rgt",
      "name": "RGT"
    },
    {
      "algorithm": "gga",
      "name": "GGA-1"
    },
    {
      "algorithm": "gga",
      "name": "GGA-2"
    },
    {
      "algorithm": "ssga",
      "name": "SSGA-1"
    },
    {
      "algorithm": "ssga",
      "name": "SSGA-2"
    },
    {
      "algorithm": "dga",
      "name": "DGA-1"
    },
    {
      "algorithm": "dga",
      "name": "DGA-2"
    },
    {
      "algorithm": "dga",
      "name": "DGA-3"
    },
    {
      "algorithm": "dga",
      "name": "DGA-4"
    },
    {
      "algorithm": "ep1",
      "name": "EP1-1"
    },
    {
      "algorithm": "ep1",
      "name": "EP1-2"
    },
    {
      "algorithm": "ep2",
      "name": "EP2-1"
    },
    {
      "algorithm": "ep2",
      "name": "EP2-2"
    },
    {
      "algorithm": "shc",
      "name": "SHC"
    },
    {
      "algorithm": "sphc",
      "name": "SPHC-1"
    },
    {
      "algorithm": "sphc",
      "name": "SPHC-2"
    },
    {
      "algorithm": "sphc",
      "name": "SPHC-3"
    },
    {
      "algorithm": "sphc",
      "name": "SPHC-4"
    },
    {
      "algorithm": "sphc",
      "name": "SPHC-5"
    },
    {
      "algorithm": "pga",
      "name": "PGA"
    },
    {
      "algorithm": "cmaes",
      "name": "CMA-ES"
    },
    {
      "algorithm": "sepcmaes",
      "name": "sep-CMA-ES"
    },
    {
      "algorithm": "mapelites",
      "name": "MAP-Elites"
    }
  ],
  "problems": [
    "jump",
    "walk",
    "clearance",
    "somersault",
    "leap"
  ],
  "studyPresets": [
    "RGT",
    "GGA-1",
    "GGA-2",
    "SSGA-1",
    "SSGA-2",
    "DGA-1",
    "DGA-2",
    "DGA-3",
    "DGA-4",
    "EP1-1",
    "EP1-2",
    "EP2-1",
    "EP2-2",
    "SHC",
    "SPHC-1",
    "SPHC-2",
    "SPHC-3",
    "SPHC-4",
    "SPHC-5"
  ],
  "terms": [
    {
      "term": "maxHeight"
    },
    {
      "direction": 1.0,
      "term": "distance"
    },
    {
      "term": "clearance"
    },
    {
      "term": "airtime"
    },
    {
      "term": "leap"
    },
    {
      "direction": 1.0,
      "term": "rotation",
      "uprightOnly": false,
      "uprightTolerance": 0.7853981633974483
    },
    {
      "term": "meanSpeed"
    },
    {
      "term": "effort"
    },
    {
      "term": "noTouch"
    }
  ]
} as const;
