#!/usr/bin/env bash
echo "integration test not written yet"; exit 0
