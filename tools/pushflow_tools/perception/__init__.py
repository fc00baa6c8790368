"""The perception networks' training data, CPU trainers and evaluation (entry scripts: tools/train_perception/).

  cli                 the exit codes and the argparse parser the command lines share, the repository's folders
  bop_data            a BOP dataset with its code label images, in memory
  roi_sampling        RoI crops and their code-map targets (pose_to_bbox's geometry)
  augment             the thesis' image augmentations
  unet                the U-Net of zebrapose and cnn_detector
  onnx_export         the ONNX export OpenCV 4.6 DNN loads, and loading an export back for fine-tuning
  training            what the trainers share: command line, training loop, checkpoints, export with model card
  train_zebrapose     pushflow-train-zebrapose
  train_detector      pushflow-train-detector
  make_training_data  pushflow-make-training-data
  evaluate            pushflow-evaluate-perception
  reproduce           pushflow-reproduce-model
  finetune_study      pushflow-finetune-study
  clutter_study       pushflow-clutter-study

Each program is a module with `main(argv=None)`; tools/train_perception/<program>.py runs it.
"""
