// resave: BehaviorTree.CPP's own reading and writing of a tree file, as an editor built on it
// would save it back (tests/test_btcpp_resave.py compiles it against $BTCPP_BUILD).
//
//   resave FILE.xml > SAVED.xml
//
// Every <Action>/<Condition>/<Decorator>/<Control> model of the file's <TreeNodesModel> is
// registered as a node that does nothing, with its ports (any type, defaults kept); the file's
// main tree is created (BehaviorTreeFactory::createTree) and written back with
// BT::WriteTreeToXML(tree, false, false): what BT.CPP keeps of the file is what is printed.
#include "behaviortree_cpp/bt_factory.h"
#include "behaviortree_cpp/xml_parsing.h"
#include "tinyxml2.h"

#include <fstream>
#include <iostream>
#include <sstream>

using namespace BT;

namespace
{
class Leaf : public SyncActionNode
{
public:
  Leaf(const std::string& name, const NodeConfig& config) : SyncActionNode(name, config) {}
  NodeStatus tick() override { return NodeStatus::SUCCESS; }
};

class Check : public ConditionNode
{
public:
  Check(const std::string& name, const NodeConfig& config) : ConditionNode(name, config) {}
  NodeStatus tick() override { return NodeStatus::SUCCESS; }
};

class Pass : public DecoratorNode
{
public:
  Pass(const std::string& name, const NodeConfig& config) : DecoratorNode(name, config) {}
  NodeStatus tick() override { return child()->executeTick(); }
};

class Steps : public ControlNode
{
public:
  Steps(const std::string& name, const NodeConfig& config) : ControlNode(name, config) {}
  NodeStatus tick() override { return NodeStatus::SUCCESS; }
};

template <class T>
NodeBuilder builder()
{
  return [](const std::string& name, const NodeConfig& config) {
    return std::make_unique<T>(name, config);
  };
}

void registerModels(BehaviorTreeFactory& factory, const tinyxml2::XMLElement* models)
{
  const std::pair<const char*, PortDirection> kinds[] = {
    { "input_port", PortDirection::INPUT },
    { "output_port", PortDirection::OUTPUT },
    { "inout_port", PortDirection::INOUT },
  };
  for(auto* m = models->FirstChildElement(); m != nullptr; m = m->NextSiblingElement())
  {
    const std::string tag = m->Name();
    const char* id = m->Attribute("ID");
    if(id == nullptr || factory.builtinNodes().count(id) != 0)
    {
      continue;
    }
    TreeNodeManifest manifest;
    manifest.registration_ID = id;
    for(const auto& [port_tag, direction] : kinds)
    {
      for(auto* p = m->FirstChildElement(port_tag); p; p = p->NextSiblingElement(port_tag))
      {
        PortInfo info(direction);
        if(const char* value = p->Attribute("default"))
        {
          info.setDefaultValue(std::string(value));
        }
        manifest.ports[p->Attribute("name")] = info;
      }
    }
    if(tag == "Action")
    {
      manifest.type = NodeType::ACTION;
      factory.registerBuilder(manifest, builder<Leaf>());
    }
    else if(tag == "Condition")
    {
      manifest.type = NodeType::CONDITION;
      factory.registerBuilder(manifest, builder<Check>());
    }
    else if(tag == "Decorator")
    {
      manifest.type = NodeType::DECORATOR;
      factory.registerBuilder(manifest, builder<Pass>());
    }
    else if(tag == "Control")
    {
      manifest.type = NodeType::CONTROL;
      factory.registerBuilder(manifest, builder<Steps>());
    }
  }
}
}  // namespace

int main(int argc, char** argv)
{
  if(argc != 2)
  {
    std::cerr << "usage: resave FILE.xml\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream text;
  text << in.rdbuf();
  try
  {
    tinyxml2::XMLDocument doc;
    if(doc.Parse(text.str().c_str()) != tinyxml2::XML_SUCCESS)
    {
      std::cerr << "ERROR: not XML: " << doc.ErrorStr() << "\n";
      return 1;
    }
    BehaviorTreeFactory factory;
    const auto* root = doc.RootElement();
    if(const auto* models = root->FirstChildElement("TreeNodesModel"))
    {
      registerModels(factory, models);
    }
    factory.registerBehaviorTreeFromText(text.str());
    const char* main_tree = root->Attribute("main_tree_to_execute");
    Tree tree = main_tree ? factory.createTree(main_tree) : factory.createTree(
                                                                factory.registeredBehaviorTrees().front());
    std::cout << WriteTreeToXML(tree, false, false);
  }
  catch(std::exception& error)
  {
    std::cerr << "ERROR: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
